// A picture of the scene for people: the vessel tree with the wire and the tip's path, in
// two orthogonal views side by side (frontal x-z, as the C-arm sees it, and lateral y-z).
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "sim_core/vessel_tree.h"

namespace gw::sim {

struct ScenePictureOptions {
  double pixels_per_mm = 4.0;
  int margin_px = 20;
};

// Returns a CV_8UC3 image.
cv::Mat DrawScene(const VesselTree& vessel, const std::vector<Eigen::Vector3d>& wire_mm,
                  const std::vector<Eigen::Vector3d>& tip_path_mm,
                  const std::string& title, ScenePictureOptions options = {});

}  // namespace gw::sim
