#include "sim_core/imaging/field_of_view.h"

#include <algorithm>
#include <cstdio>

namespace gw::sim {

FieldOfViewReport CheckFieldOfView(const CArm& carm, const VesselTree& vessel, double margin_mm) {
  const CArmGeometry& g = carm.geometry();
  FieldOfViewReport report;
  const double mm_per_px_at_isocentre = g.pixel_pitch_mm / carm.magnification();
  report.field_of_view_mm[0] = g.width_px * mm_per_px_at_isocentre;
  report.field_of_view_mm[1] = g.height_px * mm_per_px_at_isocentre;
  report.clearance_mm = 1e300;
  for (int branch = 0; branch < static_cast<int>(vessel.branches().size()); ++branch) {
    const BranchSpec& b = vessel.branches()[branch];
    FieldOfViewReport::Outside worst;
    worst.beyond_edge_mm = 0;
    for (size_t k = 0; k < b.points_mm.size(); ++k) {
      if (!vessel.WireCanReach(branch, k)) continue;
      const Eigen::Vector2d px = carm.ToPixel(b.points_mm[k]);
      // The tube's radius as the detector sees it at its depth, in isocentre millimetres.
      const double radius_mm =
          b.radii_mm[k] * carm.MagnificationAt(b.points_mm[k]) / carm.magnification();
      const double to_edge_px =
          std::min({px.x(), g.width_px - px.x(), px.y(), g.height_px - px.y()});
      const double clearance = to_edge_px * mm_per_px_at_isocentre - radius_mm;
      report.clearance_mm = std::min(report.clearance_mm, clearance);
      const double beyond = margin_mm - clearance;
      if (beyond > worst.beyond_edge_mm) {
        worst.branch = b.name;
        worst.navigable = b.navigable;
        worst.point_mm = b.points_mm[k];
        worst.beyond_edge_mm = beyond;
      }
    }
    if (!worst.branch.empty()) report.outside.push_back(worst);
  }
  return report;
}

std::vector<std::string> FieldOfViewReport::Problems(const std::string& prefix) const {
  std::vector<std::string> problems;
  for (const Outside& o : outside) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s: the %sbranch '%s' leaves the %.0f x %.0f mm field of view (at the "
                  "isocentre) by %.1f mm, margin included, near (%.1f, %.1f, %.1f) mm: a tip "
                  "there cannot be tracked; enlarge width_px/height_px or pixel_pitch_mm",
                  prefix.c_str(), o.navigable ? "navigable " : "", o.branch.c_str(),
                  field_of_view_mm[0], field_of_view_mm[1], o.beyond_edge_mm, o.point_mm.x(),
                  o.point_mm.y(), o.point_mm.z());
    problems.push_back(text);
  }
  return problems;
}

}  // namespace gw::sim
