#include "sim_core/anatomy/aortic_route.h"

#include <algorithm>
#include <cmath>

namespace gw::sim {
namespace {

constexpr double kPointSpacingMm = 2.0;

// A waypoint of a centreline and the lumen radius there.
struct Waypoint {
  Vec3 p_mm;
  double radius_mm;
};

// A smooth centreline through the waypoints (a uniform Catmull-Rom spline, the end tangents
// mirrored), resampled about every kPointSpacingMm, the radius interpolated
// linearly between waypoints. The points pass through every waypoint.
BranchSpec Centreline(const std::string& name, const std::string& parent, bool navigable,
                      const std::vector<Waypoint>& w) {
  BranchSpec b;
  b.name = name;
  b.parent = parent;
  b.navigable = navigable;
  const int n = static_cast<int>(w.size());
  auto point = [&](int i) -> Vec3 {
    if (i < 0) return 2.0 * w[0].p_mm - w[1].p_mm;
    if (i >= n) return 2.0 * w[n - 1].p_mm - w[n - 2].p_mm;
    return w[i].p_mm;
  };
  for (int k = 0; k + 1 < n; ++k) {
    const Vec3 p0 = point(k - 1), p1 = point(k), p2 = point(k + 1), p3 = point(k + 2);
    const int pieces = std::max(1, static_cast<int>(std::ceil((p2 - p1).norm() / kPointSpacingMm)));
    for (int j = 0; j < pieces; ++j) {
      const double t = static_cast<double>(j) / pieces;
      const double t2 = t * t, t3 = t2 * t;
      b.points_mm.push_back(0.5 * ((2.0 * p1) + (p2 - p0) * t +
                                   (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                                   (3.0 * p1 - p0 - 3.0 * p2 + p3) * t3));
      b.radii_mm.push_back(w[k].radius_mm + (w[k + 1].radius_mm - w[k].radius_mm) * t);
    }
  }
  b.points_mm.push_back(w[n - 1].p_mm);
  b.radii_mm.push_back(w[n - 1].radius_mm);
  return b;
}

}  // namespace

VesselSpec AorticRouteV1() {
  VesselSpec spec;
  spec.name = "aortic_route_v1";
  const Vec3 bifurcation(0, -15, 0);
  // Up the right leg: common femoral, external iliac (curving medially and posteriorly over the
  // pelvic brim), common iliac, to the bifurcation.
  spec.branches.push_back(Centreline("right_iliofemoral", "", true,
                                     {{{-80, 20, -260}, 4.0},
                                      {{-78, 18, -220}, 4.0},
                                      {{-70, 10, -170}, 4.0},
                                      {{-58, 2, -125}, 4.5},
                                      {{-38, -8, -75}, 5.0},
                                      {{-18, -13, -32}, 5.0},
                                      {bifurcation, 6.0}}));
  // The aorta: abdominal, descending thoracic (left of the spine), the arch turning anteriorly
  // and to the right, the ascending aorta down to the root.
  spec.branches.push_back(Centreline("aorta", "right_iliofemoral", true,
                                     {{bifurcation, 8.0},
                                      {{0, -20, 60}, 9.0},
                                      {{0, -22, 120}, 9.0},
                                      {{2, -25, 200}, 10.0},
                                      {{8, -30, 280}, 11.0},
                                      {{16, -36, 380}, 11.0},
                                      {{20, -38, 480}, 11.5},
                                      {{20, -34, 560}, 12.0},
                                      {{16, -22, 612}, 13.0},
                                      {{6, -2, 636}, 14.0},
                                      {{-6, 18, 628}, 14.0},
                                      {{-12, 32, 600}, 14.0},
                                      {{-12, 36, 560}, 14.0},
                                      {{-10, 32, 530}, 13.0}}));
  spec.branches.push_back(Centreline("left_iliac", "right_iliofemoral", false,
                                     {{bifurcation, 5.0},
                                      {{20, -12, -35}, 5.0},
                                      {{42, -5, -85}, 4.5},
                                      {{62, 5, -140}, 4.0},
                                      {{75, 15, -200}, 4.0}}));
  // Visceral branches off the abdominal aorta, from its axis outwards.
  spec.branches.push_back(
      Centreline("right_renal", "aorta", true,
                 {{{0, -22, 112}, 3.0}, {{-25, -24, 108}, 3.0}, {{-50, -28, 100}, 2.5}}));
  spec.branches.push_back(
      Centreline("left_renal", "aorta", true,
                 {{{0, -22, 118}, 3.0}, {{25, -24, 114}, 3.0}, {{50, -28, 106}, 2.5}}));
  spec.branches.push_back(Centreline(
      "superior_mesenteric", "aorta", true,
      {{{0, -21, 140}, 3.5}, {{0, 2, 132}, 3.5}, {{2, 20, 100}, 3.0}, {{4, 28, 50}, 2.5}}));
  spec.branches.push_back(
      Centreline("coeliac_trunk", "aorta", true,
                 {{{1, -23, 165}, 3.5}, {{2, 0, 168}, 3.5}, {{4, 15, 172}, 3.0}}));
  // Supra-aortic branches off the top of the arch, cranially.
  spec.branches.push_back(Centreline("left_subclavian", "aorta", true,
                                     {{{15, -20, 614}, 5.0},
                                      {{22, -18, 650}, 5.0},
                                      {{40, -14, 690}, 4.5},
                                      {{70, -10, 705}, 4.0}}));
  spec.branches.push_back(Centreline(
      "left_common_carotid", "aorta", true,
      {{{6, -4, 636}, 4.0}, {{8, -4, 680}, 4.0}, {{14, -2, 740}, 3.5}, {{20, 0, 800}, 3.5}}));
  spec.branches.push_back(Centreline(
      "brachiocephalic", "aorta", true,
      {{{-4, 12, 632}, 6.0}, {{-10, 12, 670}, 6.0}, {{-22, 10, 710}, 5.0}, {{-30, 8, 760}, 4.0}}));
  spec.insertion.branch = "right_iliofemoral";
  spec.insertion.point_mm = Vec3(-80, 20, -258);
  spec.insertion.direction = Vec3(0.05, -0.05, 1.0);
  return spec;
}

}  // namespace gw::sim
