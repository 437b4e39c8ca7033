// A picture of the scene for people: the vessel tree with the wire and the tip's path, in
// two orthogonal views side by side (frontal x-z, as the C-arm sees it, and lateral y-z).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim_core/anatomy/vessel_tree.h"

namespace gw::sim {

struct ScenePictureOptions {
  double pixels_per_mm = 4.0;
  int margin_px = 20;
};

// A polyline drawn over the vessels (a tip trajectory), and a point marker (a target).
struct ScenePath {
  std::vector<Eigen::Vector3d> points_mm;
  cv::Scalar bgr{200, 120, 30};
  int thickness_px = 1;
};
struct SceneMarker {
  Eigen::Vector3d p_mm = Eigen::Vector3d::Zero();
  cv::Scalar bgr{0, 0, 0};
};

// Returns a CV_8UC3 image.
cv::Mat DrawScene(const VesselTree& vessel, const std::vector<Eigen::Vector3d>& wire_mm,
                  const std::vector<ScenePath>& paths, const std::vector<SceneMarker>& markers,
                  const std::string& title, ScenePictureOptions options = {});
// One wire and the tip's path.
cv::Mat DrawScene(const VesselTree& vessel, const std::vector<Eigen::Vector3d>& wire_mm,
                  const std::vector<Eigen::Vector3d>& tip_path_mm, const std::string& title,
                  ScenePictureOptions options = {});

}  // namespace gw::sim
