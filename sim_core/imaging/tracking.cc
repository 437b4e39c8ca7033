#include "sim_core/imaging/tracking.h"

namespace gw::sim {

void ResamplePolyline(const std::vector<Eigen::Vector3d>& polyline, int count, double spacing,
                      int max_points, std::vector<Eigen::Vector3d>* out) {
  out->clear();
  if (count <= 0 || max_points <= 0) return;
  out->push_back(polyline[0]);
  double next = spacing;  // arc length of the next sample
  double walked = 0;      // arc length at the start of the current segment
  for (int k = 0; k + 1 < count && static_cast<int>(out->size()) < max_points; ++k) {
    const Eigen::Vector3d d = polyline[k + 1] - polyline[k];
    const double l = d.norm();
    while (next <= walked + l + 1e-12 && static_cast<int>(out->size()) < max_points) {
      out->push_back(polyline[k] + ((next - walked) / l) * d);
      next += spacing;
    }
    walked += l;
  }
}

}  // namespace gw::sim
