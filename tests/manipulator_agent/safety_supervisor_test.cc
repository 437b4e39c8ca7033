// The host safety layer, rule by rule, with its timing: a kinematic device follows the
// supervisor's set-point exactly (e-stop: at once; HOME: a homing cycle of a few ticks), time
// advances in 10 ms ticks, and every rule of safety_supervisor.h is checked where it bites. The
// last test throws seeded random command streams at it and checks the limits on every tick.
#include "manipulator_agent/safety/safety_supervisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "deploy/runtime/process_config.h"
#include "idl/config/config_loader.h"
#include "manipulator_agent/manipulator_agent_config.h"

namespace gw::manipulator {
namespace {

constexpr double kTick = 0.01;

// The default config's limits: 10 mm/s, 6.28 rad/s, 50 mm/s^2, 30 rad/s^2, 0..300 mm, 0.2 s.
SafetyLimits DefaultLimits() {
  gw::config::ManipulatorAgentConfig config;
  gw::config::LoadConfigFile(
      gw::deploy::DefaultConfigPath("manipulator_agent"), &config,
      [&](gw::config::ConfigChecker& c) { CheckManipulatorAgentConfig(config, c); });
  SafetyLimits limits = SafetyLimitsFromConfig(config);
  limits.max_base_force_n = 2.0;
  return limits;
}

class Rig {
 public:
  explicit Rig(SafetyLimits limits = DefaultLimits()) : limits_(limits), safety_(limits, 0.0) {
    safety_.OnDeviceReport(device_, 0.0);
    safety_.OnTracking(true, 0.0);
  }

  SafetySupervisor& safety() { return safety_; }
  DeviceReport& device() { return device_; }
  double now() const { return t_; }
  const SafetyOutput& last() const { return last_; }
  bool& tracking_valid() { return tracking_valid_; }
  bool& tracking_reports() { return tracking_reports_; }
  bool& device_answers() { return device_answers_; }

  bool Send(CommandKind kind, double v = 0, double w = 0,
            CommandSource source = CommandSource::kPolicy) {
    Command c;
    c.seq = ++seq_[source == CommandSource::kPolicy ? 0 : 1];
    c.source = source;
    c.kind = kind;
    c.translation_mm_s = v;
    c.rotation_rad_s = w;
    return safety_.OnCommand(c, t_);
  }

  // One control tick: the device has followed the last set-point over the tick and reports
  // where it is now, the tracking is reported, and the supervisor decides the next set-point.
  const SafetyOutput& Tick() {
    t_ += kTick;
    if (last_.action == DeviceAction::kHome) homing_ticks_ = 3;
    if (last_.action == DeviceAction::kResetEstop) device_.estop_latched = false;
    if (homing_ticks_ > 0) {
      device_.homing = --homing_ticks_ > 0;
      if (!device_.homing) {
        device_.homed = true;
        device_.inserted_mm = 0;
      }
    }
    const bool moves = last_.action == DeviceAction::kVelocity;
    device_.translation_speed_mm_s = moves ? last_.translation_mm_s : 0;
    device_.rotation_speed_rad_s = moves ? last_.rotation_rad_s : 0;
    device_.inserted_mm += device_.translation_speed_mm_s * kTick;
    device_.rotation_rad += device_.rotation_speed_rad_s * kTick;
    if (device_answers_) safety_.OnDeviceReport(device_, t_);
    if (tracking_reports_) safety_.OnTracking(tracking_valid_, t_);
    last_ = safety_.Update(t_);
    return last_;
  }
  void Run(double seconds) {
    const int ticks = static_cast<int>(std::lround(seconds / kTick));
    for (int k = 0; k < ticks; ++k) Tick();
  }
  // The same command every tick (a policy at the control rate would send one per 133 ms; per
  // tick keeps the watchdog out of the rules not under test).
  void Drive(double seconds, CommandKind kind, double v = 0, double w = 0,
             CommandSource source = CommandSource::kPolicy) {
    const int ticks = static_cast<int>(std::lround(seconds / kTick));
    for (int k = 0; k < ticks; ++k) {
      Send(kind, v, w, source);
      Tick();
    }
  }
  // The host falls silent for `seconds` right after its last set-point (load, a debugger,
  // SIGSTOP): no ticks, no frames. The device follows the set-point for its watchdog plus the
  // protocol's 10 ms, then brakes at the weakest deceleration docs/device_protocol.md allows
  // (80 % of the host's limit), as a firmware would; then the host comes back. Returns the
  // travel's extreme towards the direction of motion.
  double Stall(double seconds) {
    const double dt = 1e-3;
    const double follow_s = limits_.device_watchdog_s + 0.010;
    const double braking = 0.8 * limits_.max_translation_acceleration_mm_s2;
    double v = last_.action == DeviceAction::kVelocity ? last_.translation_mm_s : 0;
    double extreme = device_.inserted_mm;
    for (double s = 0; s < seconds; s += dt) {
      if (s >= follow_s)
        v = v > 0 ? std::max(0.0, v - braking * dt) : std::min(0.0, v + braking * dt);
      device_.inserted_mm += v * dt;
      extreme = last_.translation_mm_s >= 0 ? std::max(extreme, device_.inserted_mm)
                                            : std::min(extreme, device_.inserted_mm);
    }
    t_ += seconds;
    device_.translation_speed_mm_s = v;
    return extreme;
  }
  // Homed by the policy's HOME (no fault latched), then a few ticks.
  void Home() {
    ASSERT_TRUE(Send(CommandKind::kHome)) << safety_.last_refusal();
    Run(0.1);
    ASSERT_TRUE(device_.homed);
  }

 private:
  SafetyLimits limits_;
  SafetySupervisor safety_;
  DeviceReport device_;
  SafetyOutput last_;
  double t_ = 0;
  uint64_t seq_[2] = {0, 0};
  int homing_ticks_ = 0;
  bool tracking_valid_ = true;
  bool tracking_reports_ = true;
  bool device_answers_ = true;
};

TEST(SafetySupervisor, NoMotionBeforeHoming) {
  Rig rig;
  rig.Drive(0.2, CommandKind::kVelocity, 5, 1);
  EXPECT_EQ(rig.last().translation_mm_s, 0);
  EXPECT_EQ(rig.last().action, DeviceAction::kStop);
  EXPECT_NE(rig.last().reason.find("not homed"), std::string::npos) << rig.last().reason;
  rig.Home();
  rig.Drive(0.2, CommandKind::kVelocity, 5, 1);
  EXPECT_NEAR(rig.last().translation_mm_s, 5, 1e-9);
  EXPECT_EQ(rig.last().mode, SafetyMode::kMoving);
}

TEST(SafetySupervisor, SpeedsAreClampedAndCounted) {
  Rig rig;
  rig.Home();
  rig.Send(CommandKind::kVelocity, 1000, -1000);
  double max_v = 0, max_w = 0;
  for (int k = 0; k < 50; ++k) {
    rig.Send(CommandKind::kVelocity, 1000, -1000);
    rig.Tick();
    max_v = std::max(max_v, std::abs(rig.last().translation_mm_s));
    max_w = std::max(max_w, std::abs(rig.last().rotation_rad_s));
  }
  EXPECT_NEAR(max_v, 10, 1e-9);
  EXPECT_NEAR(max_w, 6.28, 1e-9);
  EXPECT_EQ(rig.safety().counters().clamped, 51u);
}

TEST(SafetySupervisor, AccelerationIsLimitedEvenForStops) {
  Rig rig;
  rig.Home();
  double previous = 0, max_step = 0;
  CommandKind kind = CommandKind::kVelocity;
  double speed = 10;
  auto watch = [&] {
    rig.Send(kind, speed, 0);
    rig.Tick();
    max_step = std::max(max_step, std::abs(rig.last().translation_mm_s - previous));
    previous = rig.last().translation_mm_s;
  };
  for (int k = 0; k < 30; ++k) watch();
  EXPECT_NEAR(previous, 10, 1e-9);
  kind = CommandKind::kStop;
  speed = 0;
  for (int k = 0; k < 30; ++k) watch();
  EXPECT_EQ(previous, 0);
  EXPECT_LE(max_step, 50 * kTick + 1e-9);  // 50 mm/s^2
  EXPECT_GT(max_step, 0.9 * 50 * kTick);
}

TEST(SafetySupervisor, ANotFiniteVelocityIsAStop) {
  Rig rig;
  rig.Home();
  rig.Drive(0.5, CommandKind::kVelocity, 8, 2);
  ASSERT_NEAR(rig.last().translation_mm_s, 8, 1e-9);
  EXPECT_TRUE(rig.Send(CommandKind::kVelocity, std::numeric_limits<double>::quiet_NaN(), 2));
  rig.Drive(0.25, CommandKind::kVelocity, std::numeric_limits<double>::quiet_NaN(), 2);
  EXPECT_EQ(rig.last().translation_mm_s, 0);
  EXPECT_EQ(rig.last().rotation_rad_s, 0);
  rig.Drive(0.1, CommandKind::kVelocity, 1, std::numeric_limits<double>::infinity());
  EXPECT_EQ(rig.last().translation_mm_s, 0);
  EXPECT_EQ(rig.safety().counters().not_finite, 1u + 25u + 10u);
}

TEST(SafetySupervisor, TravelStopsAtTheLimitAndMotionAwayIsFree) {
  Rig rig;
  rig.Home();
  rig.device().inserted_mm = 290;
  double max_x = 0;
  for (int k = 0; k < 500; ++k) {
    rig.Send(CommandKind::kVelocity, 10, 0);
    rig.Tick();
    max_x = std::max(max_x, rig.device().inserted_mm);
  }
  EXPECT_LE(max_x, 300.0);
  EXPECT_GT(max_x, 299.0);  // it gets there
  EXPECT_LT(rig.last().translation_mm_s, 0.5);
  EXPECT_EQ(rig.last().reason, "travel limit");
  for (int k = 0; k < 50; ++k) {
    rig.Send(CommandKind::kVelocity, -5, 0);
    rig.Tick();
  }
  EXPECT_NEAR(rig.last().translation_mm_s, -5, 1e-9);
  // And at the other end.
  rig.device().inserted_mm = 3;
  double min_x = 3;
  for (int k = 0; k < 300; ++k) {
    rig.Send(CommandKind::kVelocity, -10, 0);
    rig.Tick();
    min_x = std::min(min_x, rig.device().inserted_mm);
  }
  EXPECT_GE(min_x, -1e-9);
}

// The travel rule does not count on the next tick: whenever the host stalls on the way to a
// limit, the device's own watchdog stop still ends at or before it.
TEST(SafetySupervisor, TravelHoldsWhenTheHostStallsAtAnyMoment) {
  const SafetyLimits limits = DefaultLimits();
  for (double direction : {+1.0, -1.0}) {
    for (int stall_at_tick = 0; stall_at_tick < 300; stall_at_tick += 3) {
      Rig rig;
      rig.Home();
      rig.device().inserted_mm =
          direction > 0 ? limits.max_travel_mm - 8 : limits.min_travel_mm + 8;
      for (int k = 0; k < stall_at_tick; ++k) {
        rig.Send(CommandKind::kVelocity, direction * limits.max_translation_speed_mm_s, 0);
        rig.Tick();
      }
      const double extreme = rig.Stall(1.0);
      if (direction > 0) {
        ASSERT_LE(extreme, limits.max_travel_mm + 1e-9) << "stalled at tick " << stall_at_tick;
      } else {
        ASSERT_GE(extreme, limits.min_travel_mm - 1e-9) << "stalled at tick " << stall_at_tick;
      }
    }
  }
  // It still gets there when the host does not stall, and never past it.
  Rig rig;
  rig.Home();
  rig.device().inserted_mm = limits.max_travel_mm - 8;
  rig.Drive(5.0, CommandKind::kVelocity, limits.max_translation_speed_mm_s);
  EXPECT_GT(rig.device().inserted_mm, limits.max_travel_mm - 0.05);
  EXPECT_LE(rig.device().inserted_mm, limits.max_travel_mm);
  EXPECT_EQ(rig.last().translation_mm_s, 0) << "it stands at the limit, it does not creep";
  EXPECT_EQ(rig.last().action, DeviceAction::kStop);
}

// Far from the limits the travel rule takes nothing: the full speed is free up to 3.85 mm from
// a limit (10 mm/s for 0.26 s, then 10^2 / (2 * 40) mm of braking).
TEST(SafetySupervisor, TheTravelRuleSlowsOnlyNearALimit) {
  Rig rig;
  rig.Home();
  rig.device().inserted_mm = 150;
  rig.Drive(0.5, CommandKind::kVelocity, 10);
  EXPECT_NEAR(rig.last().translation_mm_s, 10, 1e-9);
  EXPECT_EQ(rig.last().reason, "");
  rig.device().inserted_mm = 300 - 4.1;  // 4.0 mm after this tick's motion
  rig.Send(CommandKind::kVelocity, 10);
  EXPECT_NEAR(rig.Tick().translation_mm_s, 10, 1e-9);
  rig.device().inserted_mm = 300 - 3.1;
  rig.Send(CommandKind::kVelocity, 10);
  EXPECT_LT(rig.Tick().translation_mm_s, 9.0);
  EXPECT_EQ(rig.last().reason, "travel limit");
}

TEST(SafetySupervisor, TheWatchdogStopsWithinItsTimeoutAndCommandsResume) {
  Rig rig;
  rig.Home();
  rig.Drive(0.49, CommandKind::kVelocity, 10, 3);
  rig.Send(CommandKind::kVelocity, 10, 3);
  const double last_command_s = rig.now();
  // Still following until the timeout (0.2 s), then a STOP at once: the commander is gone, the
  // device brakes at its own rate (a ramp at 50 mm/s^2 would move it for another 0.2 s).
  const double timeout = rig.safety().limits().watchdog_timeout_s;
  ASSERT_EQ(timeout, 0.2);
  double stop_started = -1, stopped_at = -1;
  for (int k = 0; k < 100; ++k) {
    rig.Tick();
    const double since = rig.now() - last_command_s;
    if (since < timeout - 1e-9) {
      ASSERT_NEAR(rig.last().translation_mm_s, 10, 1e-9) << since;
    }
    if (stop_started < 0 && rig.last().mode == SafetyMode::kWatchdogStop) stop_started = since;
    if (stopped_at < 0 && rig.last().translation_mm_s == 0 && rig.last().rotation_rad_s == 0)
      stopped_at = since;
  }
  EXPECT_NEAR(stop_started, timeout + kTick, 0.0101);
  EXPECT_GT(stopped_at, timeout);
  EXPECT_NEAR(stopped_at, stop_started, 1e-9);  // the same tick: not ramped
  EXPECT_EQ(rig.last().action, DeviceAction::kStop);
  EXPECT_EQ(rig.last().mode, SafetyMode::kWatchdogStop);
  EXPECT_EQ(rig.safety().counters().watchdog_stops, 1u);
  // WatchdogDue tells a coarse ticker when to update: past the timeout, until acted on.
  EXPECT_FALSE(rig.safety().WatchdogDue(rig.now()));  // already stopping
  rig.Send(CommandKind::kVelocity, 4, 0);
  const double sent = rig.now();
  rig.Tick();  // moving again
  EXPECT_FALSE(rig.safety().WatchdogDue(sent + timeout - 0.001));
  EXPECT_TRUE(rig.safety().WatchdogDue(sent + timeout + 0.001));
  rig.Drive(0.3, CommandKind::kVelocity, 4, 0);
  EXPECT_NEAR(rig.last().translation_mm_s, 4, 1e-9);
  EXPECT_EQ(rig.last().mode, SafetyMode::kMoving);
}

TEST(SafetySupervisor, LostTrackingStopsThePolicyUntilItIsBack) {
  Rig rig;
  rig.Home();
  auto drive = [&](double seconds) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / kTick)); ++k) {
      rig.Send(CommandKind::kVelocity, 6, 0);
      rig.Tick();
    }
  };
  drive(0.3);
  ASSERT_NEAR(rig.last().translation_mm_s, 6, 1e-9);
  rig.tracking_valid() = false;
  rig.Send(CommandKind::kVelocity, 6, 0);
  rig.Tick();  // the first tick without tracking is a STOP already: blind, not ramped
  EXPECT_EQ(rig.last().translation_mm_s, 0);
  EXPECT_EQ(rig.last().action, DeviceAction::kStop);
  drive(0.3);
  EXPECT_EQ(rig.last().translation_mm_s, 0);
  EXPECT_EQ(rig.last().reason, "tracking lost");
  rig.tracking_valid() = true;
  drive(0.3);
  EXPECT_NEAR(rig.last().translation_mm_s, 6, 1e-9);
  EXPECT_EQ(rig.safety().counters().tracking_stops, 1u);
  // No TrackingPoints at all for longer than their deadline (0.267 s) counts as lost too.
  rig.tracking_reports() = false;
  drive(0.25);
  EXPECT_NEAR(rig.last().translation_mm_s, 6, 1e-9);
  drive(0.05);
  EXPECT_EQ(rig.last().reason, "tracking lost");
}

TEST(SafetySupervisor, AnOperatorJogsWithoutTrackingAndTakesControlFromThePolicy) {
  Rig rig;
  rig.Home();
  rig.device().inserted_mm = 100;
  rig.tracking_valid() = false;
  rig.Drive(0.3, CommandKind::kVelocity, -3, 0, CommandSource::kOperator);
  EXPECT_NEAR(rig.last().translation_mm_s, -3, 1e-9);  // pulling back without tracking
  EXPECT_TRUE(rig.safety().operator_in_control());
  EXPECT_FALSE(rig.Send(CommandKind::kVelocity, 5, 0));
  EXPECT_EQ(rig.safety().counters().not_in_control, 1u);
  // The policy cannot release control; the operator can, and the policy starts from a stop.
  EXPECT_FALSE(rig.Send(CommandKind::kRelease));
  EXPECT_TRUE(rig.Send(CommandKind::kRelease, 0, 0, CommandSource::kOperator));
  EXPECT_FALSE(rig.safety().operator_in_control());
  rig.tracking_valid() = true;
  rig.Run(0.1);
  EXPECT_EQ(rig.last().translation_mm_s, 0);
  rig.Drive(0.3, CommandKind::kVelocity, 5, 0);
  EXPECT_NEAR(rig.last().translation_mm_s, 5, 1e-9);
}

TEST(SafetySupervisor, ALostLinkLatchesAFaultUntilTheOperatorReArmsAndHomes) {
  Rig rig;
  rig.Home();
  rig.Drive(0.2, CommandKind::kVelocity, 5, 0);
  rig.device_answers() = false;
  double fault_after = -1;
  const double quiet_from = rig.now();
  for (int k = 0; k < 30; ++k) {
    rig.Send(CommandKind::kVelocity, 5, 0);
    rig.Tick();
    if (fault_after < 0 && rig.last().mode == SafetyMode::kFault)
      fault_after = rig.now() - quiet_from;
  }
  EXPECT_GT(fault_after, 0.1);  // link_timeout_s
  EXPECT_LE(fault_after, 0.1 + 2 * kTick);
  EXPECT_EQ(rig.last().action, DeviceAction::kStop);
  // The device answers again: still no motion, and the policy cannot re-arm.
  rig.device_answers() = true;
  rig.Run(0.1);
  EXPECT_FALSE(rig.Send(CommandKind::kHome));
  rig.Drive(0.2, CommandKind::kVelocity, 5, 0);
  EXPECT_EQ(rig.last().mode, SafetyMode::kFault);
  EXPECT_EQ(rig.last().translation_mm_s, 0);
  // The operator re-arms with HOME: homing, then motion.
  EXPECT_TRUE(rig.Send(CommandKind::kHome, 0, 0, CommandSource::kOperator))
      << rig.safety().last_refusal();
  EXPECT_EQ(rig.Tick().action, DeviceAction::kHome);
  rig.Run(0.1);
  EXPECT_FALSE(rig.safety().fault_latched());
  rig.Drive(0.2, CommandKind::kVelocity, 2, 0, CommandSource::kOperator);
  EXPECT_NEAR(rig.last().translation_mm_s, 2, 1e-9);
}

TEST(SafetySupervisor, AnExplicitlyLostLinkIsAFaultAndHomeIsRefusedWhileItIsDown) {
  Rig rig;
  rig.Home();
  rig.device_answers() = false;
  rig.safety().OnLinkLost("/dev/pts/9: closed", rig.now());
  EXPECT_EQ(rig.Tick().mode, SafetyMode::kFault);
  EXPECT_FALSE(rig.Send(CommandKind::kHome, 0, 0, CommandSource::kOperator));
  EXPECT_NE(rig.safety().last_refusal().find("link is down"), std::string::npos);
}

TEST(SafetySupervisor, TheEstopLatchesAndOnlyAnOperatorClearsItWhileStopped) {
  Rig rig;
  rig.Home();
  rig.Drive(0.3, CommandKind::kVelocity, 10, 0);
  rig.safety().RequestEstop("key E pressed", rig.now());
  EXPECT_EQ(rig.Tick().action, DeviceAction::kEstop);  // at once, no ramp
  EXPECT_EQ(rig.last().translation_mm_s, 0);
  EXPECT_EQ(rig.last().mode, SafetyMode::kEstop);
  rig.Drive(0.2, CommandKind::kVelocity, 10, 0);
  EXPECT_EQ(rig.last().mode, SafetyMode::kEstop);
  EXPECT_FALSE(rig.Send(CommandKind::kResetEstop));  // not from the policy
  // Not while the device still moves.
  rig.device().translation_speed_mm_s = 3;
  rig.safety().OnDeviceReport(rig.device(), rig.now());
  EXPECT_FALSE(rig.Send(CommandKind::kResetEstop, 0, 0, CommandSource::kOperator));
  rig.device().translation_speed_mm_s = 0;
  rig.safety().OnDeviceReport(rig.device(), rig.now());
  EXPECT_TRUE(rig.Send(CommandKind::kResetEstop, 0, 0, CommandSource::kOperator));
  EXPECT_FALSE(rig.safety().estop_latched());
  // An e-stop command from anyone latches it; so does the device's own e-stop.
  EXPECT_TRUE(rig.Send(CommandKind::kEstop));
  EXPECT_TRUE(rig.safety().estop_latched());
  EXPECT_TRUE(rig.Send(CommandKind::kResetEstop, 0, 0, CommandSource::kOperator));
  EXPECT_EQ(rig.Tick().action, DeviceAction::kResetEstop);  // the device's latch is reset too
  rig.Tick();
  EXPECT_FALSE(rig.safety().estop_latched());
  rig.device().estop_latched = true;  // its own button
  rig.Tick();
  EXPECT_EQ(rig.Tick().mode, SafetyMode::kEstop);
  // A device that does not clear its latch after a reset latches the host again.
  rig.device().translation_speed_mm_s = 0;
  EXPECT_TRUE(rig.Send(CommandKind::kResetEstop, 0, 0, CommandSource::kOperator));
  rig.safety().Update(rig.now());  // the reset goes out; the device ignores it
  rig.safety().OnDeviceReport(rig.device(), rig.now() + 0.6);
  EXPECT_TRUE(rig.safety().estop_latched());
}

TEST(SafetySupervisor, ForceAboveTheLimitAndDeviceFaultsLatchAFault) {
  Rig rig;
  rig.Home();
  rig.Drive(0.1, CommandKind::kVelocity, 5, 0);
  rig.device().force_valid = true;
  rig.device().base_force_n = 2.5;  // limit 2 N
  rig.Tick();
  EXPECT_EQ(rig.Tick().mode, SafetyMode::kFault);
  EXPECT_NE(rig.safety().fault().find("base force"), std::string::npos);

  Rig other;
  other.Home();
  other.device().faults = 1 << 3;  // the device's own watchdog: not a fault of the host's
  other.Tick();
  EXPECT_FALSE(other.safety().fault_latched());
  other.device().faults = 1 << 1;  // encoder error
  other.Tick();
  EXPECT_TRUE(other.safety().fault_latched());
}

TEST(SafetySupervisor, OlderOrRepeatedSequenceNumbersAreIgnored) {
  Rig rig;
  rig.Home();
  Command c;
  c.kind = CommandKind::kVelocity;
  c.translation_mm_s = 4;
  c.seq = 100;
  EXPECT_TRUE(rig.safety().OnCommand(c, rig.now()));
  c.translation_mm_s = 9;
  EXPECT_FALSE(rig.safety().OnCommand(c, rig.now()));  // the same seq again
  c.seq = 99;
  EXPECT_FALSE(rig.safety().OnCommand(c, rig.now()));  // an older one
  EXPECT_EQ(rig.safety().counters().stale, 2u);
  rig.Run(0.15);  // within the watchdog
  EXPECT_NEAR(rig.last().translation_mm_s, 4, 1e-9);
  // A restarted writer counts from the start again once its change was seen.
  rig.safety().OnWriterChanged(CommandSource::kPolicy);
  c.seq = 1;
  EXPECT_TRUE(rig.safety().OnCommand(c, rig.now()));
}

// Random command streams: kinds, values (NaN, huge, negative), gaps, sources. On every tick the
// set-point stays within the speed and acceleration limits (the e-stop may stop at once), the
// device within its travel, and after the stream ends it stops within the watchdog bound.
TEST(SafetySupervisor, RandomCommandStreamsNeverBreakTheLimits) {
  const SafetyLimits limits = DefaultLimits();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    Rig rig;
    rig.Home();
    rig.device().inserted_mm = 300 * unit(rng);
    double previous_v = 0, previous_w = 0;
    const int ticks = 100 + static_cast<int>(rng() % 400);
    int gap_ticks = 0;  // ticks without commands: the watchdog's part
    for (int k = 0; k < ticks; ++k) {
      if (gap_ticks > 0) {
        --gap_ticks;
      } else if (unit(rng) < 0.05) {
        gap_ticks = static_cast<int>(rng() % 50);
      } else if (unit(rng) < 0.7) {
        const double r = unit(rng);
        const CommandKind kind = r < 0.8    ? CommandKind::kVelocity
                                 : r < 0.9  ? CommandKind::kStop
                                 : r < 0.93 ? CommandKind::kHome
                                            : CommandKind::kRelease;
        double v = (unit(rng) - 0.5) * 60, w = (unit(rng) - 0.5) * 40;
        if (unit(rng) < 0.02) v = std::numeric_limits<double>::quiet_NaN();
        rig.Send(kind, v, w, unit(rng) < 0.1 ? CommandSource::kOperator : CommandSource::kPolicy);
      }
      rig.tracking_valid() = unit(rng) > 0.05;
      const SafetyOutput& out = rig.Tick();
      const bool estop = out.action == DeviceAction::kEstop;
      ASSERT_LE(std::abs(out.translation_mm_s), limits.max_translation_speed_mm_s + 1e-9);
      ASSERT_LE(std::abs(out.rotation_rad_s), limits.max_rotation_speed_rad_s + 1e-9);
      if (!estop && out.action == DeviceAction::kVelocity) {
        ASSERT_LE(std::abs(out.translation_mm_s - previous_v),
                  limits.max_translation_acceleration_mm_s2 * kTick + 1e-9)
            << "trial " << trial << " tick " << k;
        ASSERT_LE(std::abs(out.rotation_rad_s - previous_w),
                  limits.max_rotation_acceleration_rad_s2 * kTick + 1e-9);
      }
      previous_v = out.translation_mm_s;
      previous_w = out.rotation_rad_s;
      ASSERT_GE(rig.device().inserted_mm, limits.min_travel_mm - 1e-9) << "trial " << trial;
      ASSERT_LE(rig.device().inserted_mm, limits.max_travel_mm + 1e-9) << "trial " << trial;
    }
    // The stream ends (or its writer was killed): a STOP once the watchdog expires, not a ramp.
    const double bound = limits.watchdog_timeout_s + 2 * kTick;
    rig.Run(bound);
    EXPECT_EQ(rig.last().translation_mm_s, 0) << "trial " << trial;
    EXPECT_EQ(rig.last().rotation_rad_s, 0) << "trial " << trial;
  }
}

}  // namespace
}  // namespace gw::manipulator
