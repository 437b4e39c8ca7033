// The wire as a ridge: a multiscale Hessian filter in the attenuation image.
//
// The attenuation image is A = -log(I / I_max): a wire adds its attenuation to whatever lies
// behind it, so its contrast in A does not depend on exposure, gain or how bright the background
// is. The ridge strength at a pixel is, over the scales sigma,
//   max  sigma^2 * (-lambda2) * exp(-(lambda1 / lambda2)^2 / (2 beta^2))   where lambda2 < 0,
// lambda1, lambda2 the Hessian's eigenvalues with |lambda1| <= |lambda2|: Frangi's vesselness
// (Frangi et al., MICCAI 1998) with its blob term, but with the scale-normalised curvature
// itself in place of the "structureness" term 1 - exp(-S^2 / 2c^2), which would saturate and
// lose the line's contrast. So the strength is in attenuation units (a wire of attenuation h
// and about 2.2 sigma wide scores about 0.5 h) and the hysteresis thresholds are physical.
// The sign restricts it to lines that attenuate more than their surroundings: the wire, not
// the gaps between vessels.
//
// The smooth background (soft tissue, bone) needs no removal before the Hessian: at the wire's
// scale its second derivatives are negligible (a blob of size S contributes ~ (sigma / S)^2 of
// its contrast). Where the wire's own profile is measured (the tip, wire_tracker.h) the
// background is the local level just beyond the wire.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "idl/config/tracker.pb.h"
#include "tracker/core/scratch_image.h"

namespace gw::tracker {

class RidgeFilter {
 public:
  explicit RidgeFilter(const gw::config::RidgeFilterConfig& config);

  // attenuation: CV_32F. strength: CV_32F, >= 0, the same size.
  void Apply(const cv::Mat& attenuation, cv::Mat* strength);

 private:
  struct Scale {
    double sigma_px;
    cv::Mat g0, g1, g2;  // Gaussian and its first and second derivatives, column vectors
  };
  std::vector<Scale> scales_;
  double beta_;
  ScratchImage dxx_, dyy_, dxy_;
};

// A = -log(max(I, floor) / full_scale) for an 8- or 16-bit frame, CV_32F.
void ToAttenuation(const cv::Mat& frame, cv::Mat* attenuation);

}  // namespace gw::tracker
