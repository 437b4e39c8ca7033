// The liver's ostia under the simplest manoeuvre (turn the base, push straight on): each vein
// must be entered and run deep into with the tip aimed at it, at a sliding contact force.
// Vena hepatica intermedia leaves the IVC only 30 deg off its axis and overlaps it for 23 mm;
// v1's sharp ostium still catches the tip there, v2's flared one (porcine_liver.h) does not.
#include <gtest/gtest.h>

#include "sim_core/porcine_liver.h"
#include "sim_core/simulator.h"
#include "sim_core/turn_then_push.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPushMm = 60.0;
constexpr double kPushSpeedMmS = 5.0;

TurnThenPushResult PushFrom(const VesselTree& liver, double base_angle_deg) {
  Simulator sim(testing::DefaultSimConfig(), liver, 1.0 / 7.5);
  return TurnThenPush(sim, base_angle_deg * kPi / 180.0, kPushMm, kPushSpeedMmS);
}

// A base angle a points the angled tip at azimuth -a; dextra leaves the IVC at azimuth 180.
TEST(LiverOstia, APushAimedAtDextraRunsDeepThroughV2sFlaredOstium) {
  const VesselTree v2(PorcineLiverV2());
  const int dextra = v2.BranchIndex("vena_hepatica_dextra");
  for (double angle_deg : {150.0, 180.0, 210.0}) {
    const TurnThenPushResult r = PushFrom(v2, angle_deg);
    EXPECT_EQ(r.final_branch, dextra) << angle_deg << " deg";
    EXPECT_GT(r.final_depth_mm, 30.0) << angle_deg << " deg";
    // Sliding along the wall, not jammed against a lip.
    EXPECT_LT(r.max_contact_force_n, 0.5) << angle_deg << " deg";
  }
}

// Intermedia leaves the IVC at azimuth 80 deg, so base angles around 280 deg aim at it.
TEST(LiverOstia, APushAimedAtIntermediaRunsPastWhereItLeavesTheIvc) {
  const VesselTree v2(PorcineLiverV2());
  const int intermedia = v2.BranchIndex("vena_hepatica_intermedia");
  for (double angle_deg : {255.0, 270.0, 285.0}) {
    const TurnThenPushResult r = PushFrom(v2, angle_deg);
    EXPECT_EQ(r.final_branch, intermedia) << angle_deg << " deg";
    EXPECT_GT(r.final_depth_mm, 40.0) << angle_deg << " deg";
    EXPECT_LT(r.max_contact_force_n, 0.5) << angle_deg << " deg";
  }
}

TEST(LiverOstia, V1sSharpIntermediaOstiumCatchesTheTip) {
  const VesselTree v1(PorcineLiverV1());
  const TurnThenPushResult r = PushFrom(v1, 270.0);
  EXPECT_EQ(r.final_branch, v1.BranchIndex("vena_hepatica_intermedia"));
  EXPECT_LT(r.final_depth_mm, 20.0);
  EXPECT_GT(r.max_contact_force_n, 1.0);
}

}  // namespace
}  // namespace gw::sim
