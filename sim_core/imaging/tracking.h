// Tracking points: the wire resampled at a fixed spacing from the tip, as a fluoroscopy tracker
// reports it (docs/architecture.md, section 3: 1 mm apart, point 0 = tip).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace gw::sim {

// Points at arc lengths 0, spacing, 2 spacing, ... along the polyline (from its first point),
// at most max_points and never past its end. Appends to `out` (cleared first).
void ResamplePolyline(const std::vector<Eigen::Vector3d>& polyline, int count, double spacing_mm,
                      int max_points, std::vector<Eigen::Vector3d>* out);

}  // namespace gw::sim
