// The steering probe (sim_core/probes/steer_to_branch.h): it must reach the end of branches a wire
// can reach, here both children of a Y and the liver's three hepatic veins, and must not report a
// branch the wire cannot enter as reached; probing every navigable branch gives the union of
// their tip paths.
#include "sim_core/probes/steer_to_branch.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "sim_core/anatomy/porcine_liver.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

constexpr int kMaxSteps = 600;

SteerToBranchResult Steer(const VesselTree& vessel, const std::string& branch) {
  Simulator sim(testing::DefaultSimConfig(), vessel, 1.0 / 7.5);
  return SteerToBranch(sim, vessel.BranchIndex(branch), kMaxSteps);
}

TEST(SteerToBranch, ReachesTheEndOfBothChildrenOfAY) {
  const VesselTree y(testing::YBifurcation());
  for (const char* child : {"left", "right"}) {
    const SteerToBranchResult r = Steer(y, child);
    EXPECT_TRUE(r.entered) << child;
    EXPECT_TRUE(r.reached_end) << child << ": " << r.deepest_mm << " of " << r.branch_length_mm;
    EXPECT_GT(r.deepest_mm, r.branch_length_mm - 5.0) << child;
    EXPECT_LT(r.steps, kMaxSteps) << child;
    EXPECT_EQ(r.tip_path_mm.size(), static_cast<size_t>(r.steps)) << child;
  }
}

TEST(SteerToBranch, ReachesTheEndOfEachHepaticVeinOfTheLiver) {
  // Vena hepatica intermedia runs 30 deg off the IVC: this also checks that no wall stands
  // where the IVC and the vein share their lumen.
  const VesselTree liver(PorcineLiverV2());
  for (const char* vein :
       {"vena_hepatica_dextra", "vena_hepatica_intermedia", "vena_hepatica_sinistra"}) {
    const SteerToBranchResult r = Steer(liver, vein);
    EXPECT_TRUE(r.reached_end) << vein << ": " << r.deepest_mm << " of " << r.branch_length_mm;
    EXPECT_LT(r.max_contact_force_n, 0.5) << vein;
  }
}

TEST(SteerToBranch, EntersASideBranchOfAStraightTrunkOnEverySide) {
  // The liver's dextra_3 (58 deg, 2.4 mm, from a 4.6 mm vein), here on a straight trunk and
  // turned around it every 45 deg: from a straight approach the tip gets into it on every side,
  // so where the probe misses such a branch in the liver, the approach (the wire pressed to
  // one wall by the turn behind it) is the cause, not the junction.
  for (int azimuth_deg = 0; azimuth_deg < 360; azimuth_deg += 45) {
    const VesselTree vessel(testing::SideBranch(58, 4.6, 2.4, azimuth_deg));
    const SteerToBranchResult r = Steer(vessel, "side");
    EXPECT_TRUE(r.entered) << azimuth_deg << " deg";
    EXPECT_GT(r.deepest_mm, 30.0) << azimuth_deg << " deg";
    EXPECT_LT(r.max_contact_force_n, 0.5) << azimuth_deg << " deg";
  }
}

TEST(SteerToBranch, DoesNotReachABranchNarrowerThanTheWire) {
  // A side branch of 0.2 mm radius: the wire's contact radius (0.3 mm) cannot fit.
  VesselSpec spec = testing::SideBranch(45, 4, 0.2);
  const VesselTree vessel(spec);
  const SteerToBranchResult r = Steer(vessel, "side");
  EXPECT_FALSE(r.reached_end);
  EXPECT_LT(r.deepest_mm, 5.0);
  EXPECT_EQ(r.steps, kMaxSteps);
}

// Every navigable branch probed from a fresh simulator: the union of the probe's tip paths,
// which reaches the end of both children of a Y (gw-eval's probe-reachable split uses it).
TEST(ProbeReachedTipPoints, IsEveryNavigableBranchsTipPath) {
  const VesselTree y(testing::YBifurcation());
  std::vector<std::string> failed;
  const std::vector<Vec3> points =
      ProbeReachedTipPoints(testing::DefaultSimConfig(), y, 1.0 / 7.5, {}, kMaxSteps, &failed);
  EXPECT_TRUE(failed.empty());
  size_t expected = 0;
  for (int b = 0; b < static_cast<int>(y.branches().size()); ++b) {
    if (!y.branches()[b].navigable) continue;
    Simulator sim(testing::DefaultSimConfig(), y, 1.0 / 7.5);
    expected += SteerToBranch(sim, b, kMaxSteps).tip_path_mm.size();
  }
  EXPECT_EQ(points.size(), expected);
  for (const char* child : {"left", "right"}) {
    const int b = y.BranchIndex(child);
    const Vec3 end = y.PointAlong(b, y.BranchLength(b));
    double nearest = 1e9;
    for (const Vec3& p : points) nearest = std::min(nearest, (p - end).norm());
    EXPECT_LT(nearest, 5.0) << child;
  }
}

TEST(CentrelineShareWithin, IsTheCoveredArcLengthOfAStraightBranch) {
  // A straight 200 mm tube from z = -50: points on its axis at z = 0 and z = 100 each cover
  // 2 r of it, radius 15: 60 of 200 mm; one at the start covers only r; none covers nothing.
  const VesselTree tube(testing::StraightTube(3.0, 200));
  EXPECT_NEAR(CentrelineShareWithin(tube, 0, {Vec3(0, 0, 0), Vec3(0, 0, 100)}, 15.0), 0.3, 0.005);
  EXPECT_NEAR(CentrelineShareWithin(tube, 0, {Vec3(0, 0, -50)}, 15.0), 0.075, 0.005);
  // 9 mm off the axis, the covered chord is 2 sqrt(15^2 - 9^2) = 24 mm.
  EXPECT_NEAR(CentrelineShareWithin(tube, 0, {Vec3(9, 0, 50)}, 15.0), 0.12, 0.005);
  EXPECT_EQ(CentrelineShareWithin(tube, 0, {}, 15.0), 0.0);
}

}  // namespace
}  // namespace gw::sim
