// The twin's motion model (twin/twin_motion_model.h): the simulated wire goes where the carriage
// puts it, one simulator step per control period, within the task's speed limits; it reports
// the simulator's base force; and a late tick is caught up period by period.
#include "manipulator_agent/twin/twin_motion_model.h"

#include <gtest/gtest.h>

#include "tests/sim_core/sim_fixtures.h"

namespace gw::manipulator {
namespace {

constexpr double kPeriodS = 1.0 / 7.5;

class Twin : public ::testing::Test {
 protected:
  Twin()
      : vessel_(gw::sim::testing::StraightTube(2, 180)),
        twin_(Settings(), gw::sim::testing::DefaultSimConfig(), vessel_, kPeriodS,
              gw::sim::ActionLimits{6.28, 10.0}) {}
  static TwinSettings Settings() {
    TwinSettings s;
    s.carriage.start_inserted_mm = 0;  // at the switch's side of home: homing is short
    s.wire_at_home_mm = 25;
    return s;
  }
  void Run(double seconds, double dt_s = 0.001) {
    for (double t = 0; t < seconds - 1e-9; t += dt_s) twin_.Step(dt_s);
  }
  void Home() {
    twin_.StartHoming();
    for (int k = 0; k < 20000 && twin_.homing(); ++k) twin_.Step(0.001);
    ASSERT_FALSE(twin_.homing());
    Run(1.0);  // the wire settles where the homed carriage puts it
  }

  gw::sim::VesselTree vessel_;
  TwinMotionModel twin_;
};

TEST_F(Twin, TheWireFollowsTheCarriageOneSimulatorStepPerPeriod) {
  Home();
  const MotionState home = twin_.State();
  EXPECT_NEAR(twin_.wire()->inserted_mm, 25 + home.wire_inserted_mm, 1e-6);
  const uint64_t steps = twin_.wire_steps();
  twin_.SetTarget(5, 1.0);
  Run(3.0);
  const MotionState c = twin_.State();
  // 3 s at 1 ms ticks: 22 or 23 whole periods (the remainder waits for the next tick).
  EXPECT_NEAR(static_cast<double>(twin_.wire_steps() - steps), 3.0 / kPeriodS, 1.0);
  // The wire lags the carriage by at most what the carriage did since the last wire step.
  EXPECT_NEAR(twin_.wire()->inserted_mm, 25 + c.wire_inserted_mm, 5 * kPeriodS + 1e-6);
  EXPECT_NEAR(twin_.wire()->rotation_rad, c.rotation_rad, 1.0 * kPeriodS + 1e-6);
  EXPECT_GT(c.wire_inserted_mm, home.wire_inserted_mm + 12);  // 3 s at 5 mm/s, after the ramp
  // The device reports the simulator's base force.
  EXPECT_TRUE(c.force_valid);
  EXPECT_EQ(c.base_force_n, twin_.wire()->signals.base_force_n);
}

TEST_F(Twin, TheWireMovesNoFasterThanTheTaskAllowsAndALateTickIsCaughtUp) {
  Home();
  const double before_mm = twin_.wire()->inserted_mm;
  const uint64_t steps = twin_.wire_steps();
  twin_.SetTarget(20, 0);  // the carriage may go 20 mm/s; the task's wire 10 mm/s
  twin_.Step(1.0);         // one tick a second late
  EXPECT_EQ(twin_.wire_steps() - steps, 7u);  // floor(1.0 / 0.1333)
  const double moved_mm = twin_.wire()->inserted_mm - before_mm;
  EXPECT_LE(moved_mm, 10.0 * 7 * kPeriodS + 1e-6);
  EXPECT_GT(moved_mm, 5.0);
}

}  // namespace
}  // namespace gw::manipulator
