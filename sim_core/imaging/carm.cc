#include "sim_core/imaging/carm.h"

#include <cmath>

namespace gw::sim {

CArm::CArm(const CArmGeometry& geometry) : g_(geometry) {
  const double a = g_.lao_deg * 3.14159265358979323846 / 180.0;
  u_axis_ = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
  depth_axis_ = Eigen::Vector3d(-std::sin(a), std::cos(a), 0);  // from source to detector
}

double CArm::DepthMm(const Eigen::Vector3d& p) const {
  return (p - g_.isocenter_mm).dot(depth_axis_);
}

double CArm::MagnificationAt(const Eigen::Vector3d& p) const {
  return g_.source_to_image_mm / (g_.source_to_isocenter_mm + DepthMm(p));
}

Eigen::Vector2d CArm::ProjectToDetector(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d r = p - g_.isocenter_mm;
  const double m = MagnificationAt(p);
  return Eigen::Vector2d(m * r.dot(u_axis_), m * r.z());
}

Eigen::Vector2d CArm::ToIsocenterMm(const Eigen::Vector3d& p) const {
  return ProjectToDetector(p) / magnification();
}

Eigen::Vector3d CArm::SourceMm() const {
  return g_.isocenter_mm - g_.source_to_isocenter_mm * depth_axis_;
}

Eigen::Vector3d CArm::DetectorPointMm(const Eigen::Vector2d& px) const {
  // ToPixel inverted at the detector plane, where the magnification is 1.
  const double du_mm = (px.x() - 0.5 * g_.width_px) * g_.pixel_pitch_mm;
  const double dv_mm = (0.5 * g_.height_px - px.y()) * g_.pixel_pitch_mm;
  return g_.isocenter_mm + (g_.source_to_image_mm - g_.source_to_isocenter_mm) * depth_axis_ +
         du_mm * u_axis_ + dv_mm * Eigen::Vector3d::UnitZ();
}

Eigen::Vector2d CArm::ToPixel(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d d = ProjectToDetector(p) / g_.pixel_pitch_mm;
  return Eigen::Vector2d(0.5 * g_.width_px + d.x(), 0.5 * g_.height_px - d.y());
}

CArmGeometry CArmFromConfig(const gw::config::ImagingConfig& imaging, const VesselTree& vessel) {
  CArmGeometry g;
  g.source_to_image_mm = imaging.source_to_image_mm();
  g.source_to_isocenter_mm = imaging.source_to_isocenter_mm();
  g.pixel_pitch_mm = imaging.pixel_pitch_mm();
  g.width_px = imaging.width_px();
  g.height_px = imaging.height_px();
  g.lao_deg = imaging.lao_deg();
  Eigen::Vector3d lo, hi;
  vessel.ReachableBounds(&lo, &hi);
  g.isocenter_mm = 0.5 * (lo + hi);
  return g;
}

}  // namespace gw::sim
