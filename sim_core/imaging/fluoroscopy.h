// Synthetic fluoroscopy: what a C-arm would show of the vessel tree (filled with contrast) and
// the wire, with photon noise and detector blur, as an 8-bit frame. For the tracker's tests,
// for videos, and for the digital-twin testbench.
//
// Model: intensity I = I0 exp(-(mu_tissue + mu_vessel * chord_vessel + mu_wire * chord_wire)),
// chords approximated by each tube's projected diameter (a tube drawn at its local
// magnification); Poisson photon noise with `photons_per_pixel` at I0 (normal approximation);
// Gaussian blur. Deterministic: the same frame index and seed give the same image.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/imaging/carm.h"

namespace gw::sim {

struct FluoroscopyOptions {
  double photons_per_pixel = 600;  // at full brightness; lower = noisier
  double blur_sigma_px = 0.8;
  double tissue_attenuation = 0.35;  // background soft tissue, dimensionless
  double vessel_attenuation = 0.35;  // contrast-filled lumen
  double wire_attenuation = 1.2;     // the radiopaque wire
  bool contrast = true;              // vessels visible (a roadmap) or not
  uint64_t seed = 1;
};

class FluoroscopyRenderer {
 public:
  FluoroscopyRenderer(const VesselTree& vessel, const CArm& carm, FluoroscopyOptions options);

  // Renders the wire polyline (world mm) into `frame` (CV_8UC1, carm height x width).
  void Render(const std::vector<Eigen::Vector3d>& wire_mm, double wire_radius_mm,
              uint64_t frame_index, cv::Mat* frame) const;

 private:
  const CArm& carm_;
  FluoroscopyOptions options_;
  cv::Mat vessel_attenuation_;  // CV_32F, precomputed once: the vessels do not move
};

}  // namespace gw::sim
