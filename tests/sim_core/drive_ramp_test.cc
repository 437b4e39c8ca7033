// The drive's ramp (sim_core/control/drive_ramp.h) against its closed form, and the simulator's
// base following it: the commanded speed reached no faster than the drive's accelerations,
// carried over from step to step, stopped by a limit of travel; without a ramp the old motion.
#include "sim_core/control/drive_ramp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim_core/physics/simulator.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

constexpr double kControlPeriodS = 1.0 / 7.5;

TEST(AxisRamp, AcceleratesAtTheLimitThenHoldsTheTarget) {
  // From 0 towards 10 mm/s at 50 mm/s^2: the target is reached at 0.2 s.
  const AxisRamp ramp(0, 10, 50);
  EXPECT_DOUBLE_EQ(ramp.SpeedAt(0), 0);
  EXPECT_DOUBLE_EQ(ramp.SpeedAt(0.1), 5);
  EXPECT_DOUBLE_EQ(ramp.SpeedAt(0.2), 10);
  EXPECT_DOUBLE_EQ(ramp.SpeedAt(0.5), 10);
  EXPECT_DOUBLE_EQ(ramp.DisplacementAt(0.1), 0.5 * 50 * 0.1 * 0.1);
  EXPECT_DOUBLE_EQ(ramp.DisplacementAt(0.2), 1.0);
  EXPECT_DOUBLE_EQ(ramp.DisplacementAt(0.5), 1.0 + 10 * 0.3);
}

TEST(AxisRamp, AReversalBrakesThroughZero) {
  // From +10 towards -10 at 50: the speed passes 0 at 0.2 s, where the axis stands furthest
  // forward (1 mm), and is back where it began at 0.4 s, at -10.
  const AxisRamp ramp(10, -10, 50);
  EXPECT_NEAR(ramp.SpeedAt(0.2), 0, 1e-12);
  EXPECT_NEAR(ramp.DisplacementAt(0.2), 1.0, 1e-12);
  EXPECT_NEAR(ramp.DisplacementAt(0.4), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(ramp.SpeedAt(0.4), -10);
  EXPECT_NEAR(ramp.DisplacementAt(0.6), -2.0, 1e-12);
}

TEST(AxisRamp, WithoutALimitTheTargetSpeedHoldsAtOnce) {
  const AxisRamp ramp(-3, 7, 0);
  EXPECT_DOUBLE_EQ(ramp.SpeedAt(0), 7);
  EXPECT_DOUBLE_EQ(ramp.DisplacementAt(0.25), 7 * 0.25);
}

TEST(AxisRamp, RefusesWhatIsNotAnAcceleration) {
  EXPECT_THROW(AxisRamp(0, 1, -1), std::invalid_argument);
  EXPECT_THROW(AxisRamp(0, 1, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(AxisRamp(std::nan(""), 1, 1), std::invalid_argument);
}

gw::config::SimConfig RampedConfig(double translation_mm_s2, double rotation_rad_s2) {
  auto config = testing::DefaultSimConfig();
  config.mutable_drive()->set_max_translation_acceleration_mm_s2(translation_mm_s2);
  config.mutable_drive()->set_max_rotation_acceleration_rad_s2(rotation_rad_s2);
  return config;
}

TEST(DriveRamp, TheSimulatorsBaseFollowsTheRampFromStepToStep) {
  // gw-manipulator's default limits (50 mm/s^2, 30 rad/s^2), full speed commanded from rest.
  const VesselTree tube(testing::StraightTube(3.0));
  Simulator sim(RampedConfig(50, 30), tube, kControlPeriodS);
  const double T = kControlPeriodS;
  const double inserted0 = sim.state().inserted_mm;
  sim.Step(Action{6.28, 10});
  // Neither axis reaches its target within the first step (0.2 s and 0.209 s).
  EXPECT_NEAR(sim.state().inserted_mm - inserted0, 0.5 * 50 * T * T, 1e-9);
  EXPECT_NEAR(sim.state().base_angle_rad, 0.5 * 30 * T * T, 1e-9);
  EXPECT_NEAR(sim.drive_speed().translation_mm_s, 50 * T, 1e-9);
  EXPECT_NEAR(sim.drive_speed().rotation_rad_s, 30 * T, 1e-9);
  // The second step starts at that speed and reaches the target within it.
  const double inserted1 = sim.state().inserted_mm, angle1 = sim.state().base_angle_rad;
  sim.Step(Action{6.28, 10});
  const double v1 = 50 * T, t_v = (10 - v1) / 50;
  EXPECT_NEAR(sim.state().inserted_mm - inserted1, v1 * t_v + 0.5 * 50 * t_v * t_v + 10 * (T - t_v),
              1e-9);
  const double w1 = 30 * T, t_w = (6.28 - w1) / 30;
  EXPECT_NEAR(sim.state().base_angle_rad - angle1,
              w1 * t_w + 0.5 * 30 * t_w * t_w + 6.28 * (T - t_w), 1e-9);
  EXPECT_DOUBLE_EQ(sim.drive_speed().translation_mm_s, 10);
  // A stop command brakes at the limit too: 10 mm/s takes 0.2 s to stand.
  const double inserted2 = sim.state().inserted_mm;
  sim.Step(Action{0, 0});
  EXPECT_NEAR(sim.state().inserted_mm - inserted2, 10 * T - 0.5 * 50 * T * T, 1e-9);
  // A reset leaves the drive standing.
  sim.Reset();
  EXPECT_EQ(sim.drive_speed().translation_mm_s, 0);
  EXPECT_EQ(sim.drive_speed().rotation_rad_s, 0);
  sim.Step(Action{0, 10});
  EXPECT_NEAR(sim.state().inserted_mm - inserted0, 0.5 * 50 * T * T, 1e-9);
}

TEST(DriveRamp, ALimitOfTravelStopsTheDrive) {
  // Retracting at full speed to the minimum insertion: there the drive stands, so a push
  // afterwards starts from rest, not from -10 mm/s.
  const VesselTree tube(testing::StraightTube(3.0));
  Simulator sim(RampedConfig(50, 30), tube, kControlPeriodS);
  for (int k = 0; k < 30; ++k) sim.Step(Action{0, -10});
  EXPECT_NEAR(sim.state().inserted_mm, sim.min_inserted_mm(), 1e-9);
  EXPECT_EQ(sim.drive_speed().translation_mm_s, 0);
  const double at_limit = sim.state().inserted_mm;
  sim.Step(Action{0, 10});
  EXPECT_NEAR(sim.state().inserted_mm - at_limit, 0.5 * 50 * kControlPeriodS * kControlPeriodS,
              1e-9);
}

TEST(DriveRamp, WithoutARampTheBaseMovesAtTheCommandedSpeedAtOnce) {
  const VesselTree tube(testing::StraightTube(3.0));
  Simulator sim(testing::DefaultSimConfig(), tube, kControlPeriodS);
  EXPECT_FALSE(sim.drive().ramps());
  const double inserted0 = sim.state().inserted_mm;
  sim.Step(Action{6.28, 10});
  EXPECT_NEAR(sim.state().inserted_mm - inserted0, 10 * kControlPeriodS, 1e-9);
  EXPECT_NEAR(sim.state().base_angle_rad, 6.28 * kControlPeriodS, 1e-9);
  // A ramp on one axis leaves the other instant.
  Simulator translation_only(RampedConfig(50, 0), tube, kControlPeriodS);
  translation_only.Step(Action{6.28, 10});
  EXPECT_NEAR(translation_only.state().base_angle_rad, 6.28 * kControlPeriodS, 1e-9);
  EXPECT_NEAR(translation_only.state().inserted_mm - inserted0,
              0.5 * 50 * kControlPeriodS * kControlPeriodS, 1e-9);
}

TEST(DriveRamp, TheSimulatorRefusesANegativeAcceleration) {
  const VesselTree tube(testing::StraightTube(3.0));
  EXPECT_THROW(Simulator(RampedConfig(-1, 0), tube, kControlPeriodS), std::invalid_argument);
}

}  // namespace
}  // namespace gw::sim
