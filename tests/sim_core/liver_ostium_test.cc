// The liver's ostia under the simplest manoeuvre (turn the base, push straight on): each vein
// must be entered and run deep into with the tip aimed at it, at a sliding contact force.
// Vena hepatica intermedia leaves the IVC only 30 deg off its axis and overlaps it for 23 mm;
// v1's sharp ostium still catches the tip there, v2's flared one (porcine_liver.h) does not.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "sim_core/anatomy/porcine_liver.h"
#include "sim_core/physics/simulator.h"
#include "sim_core/probes/turn_then_push.h"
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

// Pushes from each base angle must end deeper than depth_mm in `vein`, sliding along the wall
// (a contact force below 0.5 N), not jammed against a lip.
void ExpectGlidesIn(const VesselTree& liver, const std::string& vein,
                    std::initializer_list<double> angles_deg, double depth_mm) {
  for (double angle_deg : angles_deg) {
    const TurnThenPushResult r = PushFrom(liver, angle_deg);
    EXPECT_EQ(r.final_branch, liver.BranchIndex(vein)) << vein << ", " << angle_deg << " deg";
    EXPECT_GT(r.final_depth_mm, depth_mm) << vein << ", " << angle_deg << " deg";
    EXPECT_LT(r.max_contact_force_n, 0.5) << vein << ", " << angle_deg << " deg";
  }
}

// A base angle a points the angled tip at azimuth -a; dextra leaves the IVC at azimuth 180.
TEST(LiverOstia, APushAimedAtDextraRunsDeepThroughV2sFlaredOstium) {
  ExpectGlidesIn(VesselTree(PorcineLiverV2()), "vena_hepatica_dextra", {150.0, 180.0, 210.0}, 30.0);
}

// Intermedia leaves the IVC at azimuth 80 deg, so base angles around 280 deg aim at it.
TEST(LiverOstia, APushAimedAtIntermediaRunsPastWhereItLeavesTheIvc) {
  ExpectGlidesIn(VesselTree(PorcineLiverV2()), "vena_hepatica_intermedia", {255.0, 270.0, 285.0},
                 40.0);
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
