// The back-projection onto a registered vessel tree, on closed forms: wires drawn as the C-arm
// projects known centreline points, so the 3-D truth is exact.
#include "tracker/registration/vessel_registration.h"

#include <gtest/gtest.h>

#include "sim_core/imaging/carm.h"

namespace gw::tracker {
namespace {

using gw::sim::BranchSpec;
using gw::sim::Vec3;
using gw::sim::VesselSpec;

// A branch through `corners`, a point every 1 mm, constant radius.
BranchSpec Polyline(const std::string& name, const std::string& parent,
                    const std::vector<Vec3>& corners, double radius_mm) {
  BranchSpec b;
  b.name = name;
  b.parent = parent;
  b.points_mm.push_back(corners[0]);
  for (size_t k = 1; k < corners.size(); ++k) {
    const double length = (corners[k] - corners[k - 1]).norm();
    const int n = static_cast<int>(std::ceil(length));
    for (int i = 1; i <= n; ++i)
      b.points_mm.push_back(corners[k - 1] +
                            (static_cast<double>(i) / n) * (corners[k] - corners[k - 1]));
  }
  b.radii_mm.assign(b.points_mm.size(), radius_mm);
  return b;
}

// A trunk along +z (insertion at z = -45) that splits at the origin into "a", up and to the
// right in the image plane, and "b", which leaves to the left at another depth and comes back
// across a's path: a's and b's projections cross at (20, 0, 34) although the two are not
// connected there.
VesselSpec CrossingTree() {
  VesselSpec spec;
  spec.name = "crossing";
  spec.branches.push_back(Polyline("trunk", "", {Vec3(0, 0, -60), Vec3(0, 0, 0)}, 3));
  spec.branches.push_back(
      Polyline("a", "trunk", {Vec3(0, 0, 0), Vec3(20, 0, 20), Vec3(20, 0, 60)}, 2));
  spec.branches.push_back(Polyline(
      "b", "trunk", {Vec3(0, 0, 0), Vec3(-20, 20, 20), Vec3(22, 20, 34), Vec3(40, 20, 40)}, 2));
  spec.insertion = {"trunk", Vec3(0, 0, -45), Vec3::UnitZ()};
  return spec;
}

gw::sim::CArm TestCArm() {
  gw::sim::CArmGeometry g;  // AP view, magnification 1.5, 512 x 512 at 0.3 mm
  g.isocenter_mm = Vec3(0, 0, 0);
  return gw::sim::CArm(g);
}

gw::config::BackProjectionConfig DefaultBackProjection() {
  gw::config::BackProjectionConfig c;
  c.set_node_spacing_mm(0.5);
  c.set_tip_search_mm(3);
  c.set_max_tip_step_mm(15);
  return c;
}

// The wire's pixels, tip first, along world points from the tip back to the insertion, a
// point every 0.25 mm; `offset` shifts the projected wire (mm in x at the isocentre scale).
std::vector<Eigen::Vector2d> WirePx(const gw::sim::CArm& carm, const std::vector<Vec3>& path,
                                    const Vec3& offset = Vec3::Zero()) {
  std::vector<Eigen::Vector2d> px;
  for (size_t k = 1; k < path.size(); ++k) {
    const double length = (path[k] - path[k - 1]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / 0.25)));
    for (int i = (k == 1 ? 0 : 1); i <= n; ++i) {
      px.push_back(carm.ToPixel(path[k - 1] +
                                (static_cast<double>(i) / n) * (path[k] - path[k - 1]) + offset));
    }
  }
  return px;
}

TEST(VesselRegistration, StraightTrunkIsPlacedExactly) {
  const gw::sim::VesselTree vessel(CrossingTree());
  const gw::sim::CArm carm = TestCArm();
  VesselRegistration registration(vessel, carm, DefaultBackProjection(), 3);
  const std::vector<Eigen::Vector2d> wire = WirePx(carm, {Vec3(0, 0, -20), Vec3(0, 0, -45)});
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < 5; ++k) points.push_back(carm.ToPixel(Vec3(0, 0, -20.0 - k)));
  const BackProjection& fit = registration.Fit(wire, points);
  ASSERT_TRUE(fit.valid) << fit.reason;
  EXPECT_EQ(fit.tip_branch_name, "trunk");
  ASSERT_EQ(fit.points_world_mm.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_LT((fit.points_world_mm[k] - Vec3(0, 0, -20.0 - k)).norm(), 0.05) << "point " << k;
  }
  EXPECT_LT(fit.fit_error_px, 0.5);
  // The path starts at the insertion and ends at the tip.
  EXPECT_LT((fit.path_world_mm.front() - Vec3(0, 0, -45)).norm(), 0.5);
  EXPECT_LT((fit.path_world_mm.back() - Vec3(0, 0, -20)).norm(), 0.5);
}

TEST(VesselRegistration, TipInAChildBranchGetsItsDepth) {
  const gw::sim::VesselTree vessel(CrossingTree());
  const gw::sim::CArm carm = TestCArm();
  VesselRegistration registration(vessel, carm, DefaultBackProjection(), 3);
  // Up b, whose first stretch runs 20 mm deep: the image alone does not show it.
  const Vec3 tip(-10, 10, 10);
  const BackProjection& fit =
      registration.Fit(WirePx(carm, {tip, Vec3(0, 0, 0), Vec3(0, 0, -45)}), {carm.ToPixel(tip)});
  ASSERT_TRUE(fit.valid) << fit.reason;
  EXPECT_EQ(fit.tip_branch_name, "b");
  EXPECT_LT((fit.points_world_mm[0] - tip).norm(), 0.3);
}

TEST(VesselRegistration, FollowsTheTreeAcrossAnUnconnectedCrossing) {
  const gw::sim::VesselTree vessel(CrossingTree());
  const gw::sim::CArm carm = TestCArm();
  VesselRegistration registration(vessel, carm, DefaultBackProjection(), 3);
  // The wire pushed up a, lying 1.5 mm right of its centreline (inside the 2 mm lumen), so
  // that near the crossing b's centreline, not a's, is the nearest to the tracked tip. Each
  // frame alone (no history to follow): the path's fit to the whole wire decides.
  const Vec3 offset(1.5, 0, 0);
  for (double z = 22; z <= 50; z += 0.5) {
    registration.Reset();
    const Vec3 tip(20, 0, z);
    const auto wire = WirePx(carm, {tip, Vec3(20, 0, 20), Vec3(0, 0, 0), Vec3(0, 0, -45)}, offset);
    const BackProjection& fit = registration.Fit(wire, {wire.front()});
    ASSERT_TRUE(fit.valid) << "tip at z = " << z << ": " << fit.reason;
    EXPECT_EQ(fit.tip_branch_name, "a") << "tip at z = " << z;
    // On the ray through the tracked tip: the offset across the image is kept.
    EXPECT_LT((fit.points_world_mm[0] - (tip + offset)).norm(), 0.5) << "tip at z = " << z;
  }
}

TEST(VesselRegistration, RefusesAJumpToAnotherBranchUntilTheTrackIsDropped) {
  const gw::sim::VesselTree vessel(CrossingTree());
  const gw::sim::CArm carm = TestCArm();
  const int reacquire_after_frames = 3;
  VesselRegistration registration(vessel, carm, DefaultBackProjection(), reacquire_after_frames);
  const auto in_a =
      WirePx(carm, {Vec3(20, 0, 50), Vec3(20, 0, 20), Vec3(0, 0, 0), Vec3(0, 0, -45)});
  ASSERT_TRUE(registration.Fit(in_a, {in_a.front()}).valid);
  // The same frame geometry, but the tracked wire now runs up b (70 mm along the tree from a's
  // tip): far more than the allowed 15 mm per frame, even counting the frames without a fit.
  const auto in_b = WirePx(carm, {Vec3(-20, 20, 20), Vec3(0, 0, 0), Vec3(0, 0, -45)});
  for (int frame = 0; frame < reacquire_after_frames; ++frame) {
    const BackProjection& fit = registration.Fit(in_b, {in_b.front()});
    EXPECT_FALSE(fit.valid) << "frame " << frame;
    EXPECT_NE(fit.reason.find("max_tip_step_mm"), std::string::npos) << fit.reason;
    EXPECT_TRUE(fit.points_world_mm.empty());
  }
  // After reacquire_after_frames frames without a fit the track is dropped and b is taken.
  const BackProjection& fit = registration.Fit(in_b, {in_b.front()});
  ASSERT_TRUE(fit.valid) << fit.reason;
  EXPECT_EQ(fit.tip_branch_name, "b");
}

TEST(VesselRegistration, SmallStepsAlongTheTreeAreFollowed) {
  const gw::sim::VesselTree vessel(CrossingTree());
  const gw::sim::CArm carm = TestCArm();
  VesselRegistration registration(vessel, carm, DefaultBackProjection(), 3);
  // Pushed up the trunk and into a, 5 mm a frame: every frame fits.
  for (double z = -40; z < 0; z += 5) {
    const auto wire = WirePx(carm, {Vec3(0, 0, z), Vec3(0, 0, -45)});
    ASSERT_TRUE(registration.Fit(wire, {wire.front()}).valid) << "z = " << z;
  }
  for (double z = 5; z <= 55; z += 5) {
    const Vec3 tip = z <= 20 ? Vec3(z, 0, z) : Vec3(20, 0, z);
    std::vector<Vec3> path = {tip};
    if (z > 20) path.push_back(Vec3(20, 0, 20));
    path.push_back(Vec3(0, 0, 0));
    path.push_back(Vec3(0, 0, -45));
    const auto wire = WirePx(carm, path);
    const BackProjection& fit = registration.Fit(wire, {wire.front()});
    ASSERT_TRUE(fit.valid) << "z = " << z << ": " << fit.reason;
    EXPECT_EQ(fit.tip_branch_name, "a") << "z = " << z;
  }
}

TEST(VesselRegistration, NothingBehindTheInsertionOrOutsideTheVessels) {
  const gw::sim::VesselTree vessel(CrossingTree());
  const gw::sim::CArm carm = TestCArm();
  VesselRegistration registration(vessel, carm, DefaultBackProjection(), 3);
  // A "wire" running from the insertion backwards, down the trunk: not a way the wire can go.
  const auto backwards = WirePx(carm, {Vec3(0, 0, -58), Vec3(0, 0, -45)});
  BackProjection fit = registration.Fit(backwards, {backwards.front()});
  EXPECT_FALSE(fit.valid);
  EXPECT_NE(fit.reason.find("outside every registered vessel"), std::string::npos) << fit.reason;
  // A tip far off any vessel, and no wire at all.
  const auto astray = WirePx(carm, {Vec3(-40, 0, -20), Vec3(0, 0, -45)});
  fit = registration.Fit(astray, {astray.front()});
  EXPECT_FALSE(fit.valid);
  EXPECT_FALSE(registration.Fit({}, {}).valid);
  EXPECT_EQ(registration.last().reason, "no tracked wire");
}

}  // namespace
}  // namespace gw::tracker
