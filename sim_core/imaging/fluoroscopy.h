// Synthetic fluoroscopy: what a C-arm would show of the vessel tree (filled with contrast) and
// the wire, as an 8-bit frame. For the tracker's tests and benchmark (its ground truth), for
// videos, and for the digital-twin testbench.
//
// Model, per pixel, in the order the physics applies it:
//  1. attenuation A = tissue + anatomy(u, v) + vessels + wire: a constant soft-tissue term, a
//     static smooth background (random soft-tissue blobs and a spine-like column of vertebrae,
//     seeded), the contrast-filled lumen and the radiopaque wire, each tube drawn at its local
//     magnification with its projected diameter as the chord;
//  2. primary photons N = photons_per_pixel * heel(u, v) * exp(-A): the heel effect/vignetting
//     darkens the image towards its edges; scatter adds scatter_fraction of the mean primary
//     signal everywhere, which lowers contrast;
//  3. quantum noise: Poisson(N), drawn as N(N, N) (accurate at these counts);
//  4. detector: Gaussian blur (the scintillator's spread), a fixed per-pixel gain pattern, read
//     noise in photon units, then 8-bit quantisation with the gain set so that an unattenuated
//     pixel would be 255 (saturating).
// Deterministic: the same frame index and seed give the same image.
//
// What it still lacks against real fluoroscopy: a circular wire cross-section (the chord is flat
// across the wire), the wire's radiopaque tip marker being denser than its shaft, contrast that
// washes in and out, breathing and cardiac motion of the background, image-intensifier
// distortion (pincushion), automatic dose and brightness control changing gain between frames,
// temporal recursive filtering (lag), collimator edges and overlays (text, rulers), and other
// devices (sheath, catheter, clips) in the field of view.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/imaging/carm.h"

namespace gw::sim {

struct FluoroscopyOptions {
  double photons_per_pixel = 600;  // primary photons per pixel at full brightness; lower = noisier
  double blur_sigma_px = 0.8;
  double tissue_attenuation = 0.35;   // uniform soft tissue, dimensionless
  double anatomy_attenuation = 0.25;  // peak of the static background structure (0: flat)
  double vessel_attenuation = 0.35;   // contrast-filled lumen
  double wire_attenuation = 1.2;      // the radiopaque wire
  double heel_falloff = 0.15;         // relative brightness lost at the image corners
  double scatter_fraction = 0.1;      // scattered photons, as a fraction of the mean primary signal
  double gain_variation = 0.01;       // standard deviation of the per-pixel detector gain
  double read_noise_photons = 2.0;    // standard deviation of the electronic noise
  bool contrast = true;               // vessels visible (a roadmap) or not
  uint64_t seed = 1;
};

class FluoroscopyRenderer {
 public:
  FluoroscopyRenderer(const VesselTree& vessel, const CArm& carm, FluoroscopyOptions options);

  // Renders the wire polyline (world mm) into `frame` (CV_8UC1, carm height x width).
  void Render(const std::vector<Eigen::Vector3d>& wire_mm, double wire_radius_mm,
              uint64_t frame_index, cv::Mat* frame) const;

  const FluoroscopyOptions& options() const { return options_; }

 private:
  const CArm& carm_;
  FluoroscopyOptions options_;
  // Precomputed once: the anatomy does not move. CV_32F, carm height x width.
  cv::Mat static_attenuation_;  // tissue + anatomy + vessels
  cv::Mat heel_;                // relative primary flux
  cv::Mat gain_;                // per-pixel detector gain (mean 1)
  double scatter_photons_ = 0;
};

}  // namespace gw::sim
