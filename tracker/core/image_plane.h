// From pixels to the image plane the navigation task observes, and the frame's orientation.
//
// Pixels are (u, v): u to the right, v down, from the top-left corner of the image, so the
// centre of the top-left pixel is (0.5, 0.5). The image plane is (x, z) in millimetres at the
// isocentre, relative to the insertion point, z up:
//   x = (u - u_insertion) * pitch / magnification,  z = -(v - v_insertion) * pitch / magnification,
// the inverse of what sim_core's C-arm does (sim_core/imaging/carm.h: ToPixel, ToIsocenterMm),
// so a tracked point and the simulator's projected point of the same wire agree.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "idl/config/tracker.pb.h"

namespace gw::tracker {

class ImagePlane {
 public:
  ImagePlane(double pixel_pitch_mm, double magnification, Eigen::Vector2d insertion_px);
  explicit ImagePlane(const gw::config::TrackerConfig& config);

  Eigen::Vector2d ToPlaneMm(const Eigen::Vector2d& px) const;
  Eigen::Vector2d ToPixel(const Eigen::Vector2d& plane_mm) const;
  double px_per_mm() const { return 1.0 / mm_per_px_; }
  const Eigen::Vector2d& insertion_px() const { return insertion_px_; }

 private:
  double mm_per_px_;
  Eigen::Vector2d insertion_px_;
};

// Applies the configured rotation (clockwise) and flips to a camera frame; the result is what
// every later stage and every pixel coordinate in the config and the outputs refer to.
void OrientFrame(const cv::Mat& raw, const gw::config::ImageOrientationConfig& orientation,
                 cv::Mat* oriented);

}  // namespace gw::tracker
