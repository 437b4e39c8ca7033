#include "tracker/core/image_plane.h"

#include <stdexcept>

namespace gw::tracker {

ImagePlane::ImagePlane(double pixel_pitch_mm, double magnification, Eigen::Vector2d insertion_px)
    : mm_per_px_(pixel_pitch_mm / magnification), insertion_px_(insertion_px) {
  if (!(pixel_pitch_mm > 0) || !(magnification > 0))
    throw std::invalid_argument("ImagePlane: pixel pitch and magnification must be > 0");
}

ImagePlane::ImagePlane(const gw::config::TrackerConfig& config)
    : ImagePlane(config.pixel_pitch_mm(), config.magnification(),
                 Eigen::Vector2d(config.insertion_u_px(), config.insertion_v_px())) {}

Eigen::Vector2d ImagePlane::ToPlaneMm(const Eigen::Vector2d& px) const {
  return Eigen::Vector2d((px.x() - insertion_px_.x()) * mm_per_px_,
                         -(px.y() - insertion_px_.y()) * mm_per_px_);
}

Eigen::Vector2d ImagePlane::ToPixel(const Eigen::Vector2d& plane_mm) const {
  return Eigen::Vector2d(insertion_px_.x() + plane_mm.x() / mm_per_px_,
                         insertion_px_.y() - plane_mm.y() / mm_per_px_);
}

void OrientFrame(const cv::Mat& raw, const gw::config::ImageOrientationConfig& orientation,
                 cv::Mat* oriented) {
  const cv::Mat* current = &raw;
  cv::Mat rotated;
  switch (orientation.rotate_deg()) {
    case 0:
      break;
    case 90:
      cv::rotate(raw, rotated, cv::ROTATE_90_CLOCKWISE);
      current = &rotated;
      break;
    case 180:
      cv::rotate(raw, rotated, cv::ROTATE_180);
      current = &rotated;
      break;
    case 270:
      cv::rotate(raw, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
      current = &rotated;
      break;
    default:
      throw std::invalid_argument("orientation.rotate_deg must be 0, 90, 180 or 270");
  }
  if (orientation.flip_u() && orientation.flip_v()) {
    cv::flip(*current, *oriented, -1);
  } else if (orientation.flip_u()) {
    cv::flip(*current, *oriented, 1);
  } else if (orientation.flip_v()) {
    cv::flip(*current, *oriented, 0);
  } else if (current != oriented) {
    *oriented = current->clone();
  }
}

}  // namespace gw::tracker
