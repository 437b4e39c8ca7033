#include "sim_core/anatomy/porcine_liver.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace gw::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPointSpacingMm = 2.0;

double Deg(double d) { return d * kPi / 180.0; }

// Uniform in [lo, hi) from the raw 64-bit engine output: the standard library's
// distributions are implementation-defined, this is the same everywhere.
class Uniform {
 public:
  explicit Uniform(uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  int Int(int lo, int hi) { return std::min(hi, lo + static_cast<int>((*this)(0, hi - lo + 1))); }

 private:
  std::mt19937_64 engine_;
};

// A vein leaving `start` along `direction`, bending away from `away_from` (unit) at
// `curvature` rad/mm, radius tapering linearly from r0 to r1.
BranchSpec GrowVessel(const std::string& name, const std::string& parent, bool navigable,
                      const Vec3& start, Vec3 direction, const Vec3& bend_towards, double curvature,
                      double r0, double r1, double length) {
  BranchSpec b;
  b.name = name;
  b.parent = parent;
  b.navigable = navigable;
  Vec3 p = start;
  direction.normalize();
  const int steps = std::max(2, static_cast<int>(std::ceil(length / kPointSpacingMm)));
  const double ds = length / steps;
  for (int k = 0; k <= steps; ++k) {
    b.points_mm.push_back(p);
    b.radii_mm.push_back(r0 + (r1 - r0) * k / steps);
    // Bend towards `bend_towards` (its part orthogonal to the direction), a constant rate.
    Vec3 normal = bend_towards - bend_towards.dot(direction) * direction;
    if (normal.norm() > 1e-9) {
      direction = (direction + curvature * ds * normal.normalized()).normalized();
    }
    p += ds * direction;
  }
  return b;
}

// How far `p` lies inside the lumen of `branch` (radius minus distance to its axis; < 0 outside),
// the same measure VesselTree::QuerySegment takes per segment.
double MarginInside(const BranchSpec& branch, const Vec3& p) {
  double best = -std::numeric_limits<double>::infinity();
  for (size_t k = 0; k + 1 < branch.points_mm.size(); ++k) {
    const Vec3& a = branch.points_mm[k];
    const Vec3 ab = branch.points_mm[k + 1] - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double radius = branch.radii_mm[k] + t * (branch.radii_mm[k + 1] - branch.radii_mm[k]);
    best = std::max(best, radius - (p - (a + t * ab)).norm());
  }
  return best;
}

// Widens the ostium of `branch` where it leaves `parent` (see the header): + flare_mm up to the
// arc length where its centreline crosses the parent's wall, then + flare_mm (1 - u)^2 with u
// going 0 -> 1 over flare_length_mm.
void FlareOstium(const BranchSpec& parent, double flare_mm, double flare_length_mm,
                 BranchSpec* branch) {
  if (flare_mm <= 0.0) return;
  const auto& points = branch->points_mm;
  double s_mm = 0.0, wall_s_mm = -1.0, previous_margin = MarginInside(parent, points[0]);
  for (size_t k = 0; k < points.size(); ++k) {
    if (k > 0) s_mm += (points[k] - points[k - 1]).norm();
    const double margin = MarginInside(parent, points[k]);
    if (wall_s_mm < 0.0 && k > 0 && margin <= 0.0 && previous_margin > 0.0) {
      const double segment_mm = (points[k] - points[k - 1]).norm();
      wall_s_mm = s_mm - segment_mm * (-margin) / (previous_margin - margin);
    }
    previous_margin = margin;
    double u = 0.0;
    if (wall_s_mm >= 0.0) {
      u = flare_length_mm > 0.0 ? std::min(1.0, (s_mm - wall_s_mm) / flare_length_mm) : 1.0;
    }
    branch->radii_mm[k] += flare_mm * (1.0 - u) * (1.0 - u);
  }
}

Vec3 Spherical(double azimuth_deg, double elevation_deg) {
  // elevation measured from +z; azimuth around z from +x.
  const double el = Deg(elevation_deg), az = Deg(azimuth_deg);
  return Vec3(std::sin(el) * std::cos(az), std::sin(el) * std::sin(az), std::cos(el));
}

}  // namespace

VesselSpec MakeLiverSpec(const LiverParameters& P) {
  VesselSpec spec;
  spec.name = "porcine_liver";
  Uniform layout(P.layout_seed);

  // IVC: straight, from 110 mm below the trifurcation to 35 mm above (towards the heart).
  BranchSpec ivc =
      GrowVessel("vena_cava_inferior", "", false, Vec3(0, 0, P.trifurcation_z_mm - 110.0),
                 Vec3::UnitZ(), Vec3::UnitX(), 0.0, P.ivc_radius_mm, P.ivc_radius_mm * 0.95,
                 110.0 + P.ivc_above_trifurcation_mm);
  spec.branches.push_back(ivc);

  for (const auto& v : P.veins) {
    const Vec3 out = Spherical(v.azimuth_deg, 90.0);  // radial direction of the ostium
    // First point inside the IVC lumen, 40 % of the way from the axis to the wall.
    const Vec3 start = Vec3(0, 0, P.trifurcation_z_mm) + 0.4 * P.ivc_radius_mm * out;
    const Vec3 direction = Spherical(v.azimuth_deg, v.elevation_deg);
    BranchSpec vein =
        GrowVessel(v.name, ivc.name, true, start, direction, -Vec3::UnitZ(), v.curvature_per_mm,
                   v.ostium_radius_mm, v.end_radius_mm, v.length_mm);
    // Side branches, spread along the vein past its ostium region, placed on the unflared
    // vein so that v1 and v2 draw the same layout.
    const BranchSpec parent = vein;
    FlareOstium(ivc, P.vein_flare_mm, P.vein_flare_length_mm, &vein);
    spec.branches.push_back(vein);
    const int n = v.side_branches;
    for (int i = 0; i < n; ++i) {
      const double slot = (i + layout(0.2, 0.8)) / n;
      const size_t k = std::clamp<size_t>(
          static_cast<size_t>((0.2 + 0.7 * slot) * (parent.points_mm.size() - 1)), 2,
          parent.points_mm.size() - 3);
      const Vec3 axis = (parent.points_mm[k + 1] - parent.points_mm[k]).normalized();
      const Vec3 base = parent.points_mm[k];
      const double r_parent = parent.radii_mm[k];
      // Direction at angle off the parent axis, azimuth around it.
      const double angle = Deg(layout(P.side_branch_angle_min_deg, P.side_branch_angle_max_deg));
      const double azimuth = layout(0, 2 * kPi);
      const Vec3 u = axis.unitOrthogonal();
      const Vec3 w = axis.cross(u);
      const Vec3 radial = std::cos(azimuth) * u + std::sin(azimuth) * w;
      const Vec3 direction = std::cos(angle) * axis + std::sin(angle) * radial;
      const double r0 =
          std::min(layout(P.side_radius_min_mm, P.side_radius_max_mm), 0.7 * r_parent);
      const double length = layout(P.side_length_min_mm, P.side_length_max_mm);
      BranchSpec side = GrowVessel(std::string(v.name) + "_" + std::to_string(i + 1), v.name, true,
                                   base + 0.4 * r_parent * radial, direction, radial, 0.003, r0,
                                   std::max(0.6 * r0, 0.8), length);
      FlareOstium(vein, P.side_flare_mm, P.side_flare_length_mm, &side);
      spec.branches.push_back(side);
    }
  }

  if (P.inferior_traps) {
    // Small inferior veins between the insertion point and the trifurcation.
    const double zs[2] = {P.trifurcation_z_mm - 22.0, P.trifurcation_z_mm - 12.0};
    const double az[2] = {200.0, 330.0};
    for (int i = 0; i < 2; ++i) {
      const Vec3 out = Spherical(az[i], 90.0);
      spec.branches.push_back(GrowVessel("vena_inferior_trap_" + std::to_string(i + 1), ivc.name,
                                         false, Vec3(0, 0, zs[i]) + 0.5 * P.ivc_radius_mm * out,
                                         Spherical(az[i], 100.0), -Vec3::UnitZ(), 0.0, 1.3, 1.0,
                                         20.0));
    }
  }

  spec.insertion.branch = ivc.name;
  spec.insertion.point_mm = Vec3(0, 0, P.trifurcation_z_mm - 40.0);
  spec.insertion.direction = Vec3::UnitZ();
  return spec;
}

VesselSpec PorcineLiverV1() {
  VesselSpec spec = MakeLiverSpec(LiverParameters{});
  spec.name = "porcine_liver_v1";
  return spec;
}

LiverParameters LiverV2Parameters() {
  LiverParameters p;
  p.vein_flare_mm = 2.0;
  p.vein_flare_length_mm = 10.0;
  p.side_flare_mm = 1.0;
  p.side_flare_length_mm = 6.0;
  return p;
}

VesselSpec PorcineLiverV2() {
  VesselSpec spec = MakeLiverSpec(LiverV2Parameters());
  spec.name = "porcine_liver_v2";
  return spec;
}

LiverParameters SampleLiverParameters(uint64_t seed) {
  Uniform u(seed ^ 0x6C69766572ull);  // "liver"
  LiverParameters p;
  p.layout_seed = seed;
  p.ivc_radius_mm *= u(0.85, 1.15);
  for (auto& v : p.veins) {
    v.azimuth_deg += u(-10, 10);
    v.elevation_deg += u(-10, 10);
    v.ostium_radius_mm *= u(0.85, 1.15);
    v.end_radius_mm *= u(0.85, 1.15);
    v.length_mm *= u(0.85, 1.15);
    v.side_branches = u.Int(3, 6);
  }
  return p;
}

}  // namespace gw::sim
