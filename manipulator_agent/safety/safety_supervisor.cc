#include "manipulator_agent/safety/safety_supervisor.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gw::manipulator {

namespace {

// Below these the device counts as standing still (an e-stop may be reset).
constexpr double kStillTranslationMmS = 0.05;
constexpr double kStillRotationRadS = 0.01;
// How long the device may take to clear its own e-stop latch after an operator's reset.
constexpr double kDeviceResetTimeoutS = 0.5;
// The share of the acceleration limit the travel rule's braking curve assumes.
constexpr double kBrakingShare = 0.8;
// From the device watchdog's expiry to the start of its deceleration (docs/device_protocol.md,
// section 8: the timing a firmware must meet).
constexpr double kDeviceWatchdogToBrakingS = 0.010;
// The protocol's watchdog bit is the device's own stop, not a fault of the host's.
constexpr uint16_t kDeviceWatchdogBit = 1 << 3;

size_t Index(CommandSource source) { return source == CommandSource::kPolicy ? 0 : 1; }

const char* SourceName(CommandSource source) {
  return source == CommandSource::kPolicy ? "policy" : "operator";
}

// The fastest speed towards a limit `distance_mm` away that still stops at the limit when the
// device goes on at that speed for `reaction_s` and then decelerates at `accel_mm_s2`: the
// largest v with v reaction + v^2 / 2a <= distance. Along this curve the speed falls at less
// than `accel_mm_s2` (dv/dt = -a v / (v + a reaction)), so the acceleration rule can follow it.
double StoppingSpeed(double distance_mm, double accel_mm_s2, double reaction_s) {
  const double a_t = accel_mm_s2 * reaction_s;
  return -a_t + std::sqrt(a_t * a_t + 2.0 * accel_mm_s2 * std::max(0.0, distance_mm));
}

double Ramp(double from, double to, double max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}

}  // namespace

SafetyLimits SafetyLimitsFromConfig(const gw::config::ManipulatorAgentConfig& config) {
  SafetyLimits l;
  const auto& m = config.limits();
  l.max_translation_speed_mm_s = m.max_translation_speed_mm_s();
  l.max_rotation_speed_rad_s = m.max_rotation_speed_rad_s();
  l.max_translation_acceleration_mm_s2 = m.max_translation_acceleration_mm_s2();
  l.max_rotation_acceleration_rad_s2 = m.max_rotation_acceleration_rad_s2();
  l.min_travel_mm = m.min_travel_mm();
  l.max_travel_mm = m.max_travel_mm();
  l.watchdog_timeout_s = config.watchdog_timeout_s();
  l.device_watchdog_s = config.device_watchdog_s();
  l.stop_on_tracking_loss = config.stop_on_tracking_loss();
  l.tracking_timeout_s = config.tracking_timeout_s();
  l.link_timeout_s = config.link_timeout_s();
  l.max_base_force_n = config.max_base_force_n();
  return l;
}

std::string SafetyModeName(SafetyMode mode) {
  switch (mode) {
    case SafetyMode::kIdle:
      return "IDLE";
    case SafetyMode::kHoming:
      return "HOMING";
    case SafetyMode::kMoving:
      return "MOVING";
    case SafetyMode::kWatchdogStop:
      return "WATCHDOG_STOP";
    case SafetyMode::kEstop:
      return "ESTOP";
    case SafetyMode::kFault:
      return "FAULT";
  }
  return "?";
}

SafetySupervisor::SafetySupervisor(const SafetyLimits& limits, double now_s)
    : limits_(limits),
      last_command_s_(now_s),
      last_report_s_(now_s),
      last_tracking_s_(now_s),
      last_update_s_(now_s) {
  const bool valid = limits.max_translation_speed_mm_s > 0 && limits.max_rotation_speed_rad_s > 0 &&
                     limits.max_translation_acceleration_mm_s2 > 0 &&
                     limits.max_rotation_acceleration_rad_s2 > 0 &&
                     limits.min_travel_mm < limits.max_travel_mm && limits.watchdog_timeout_s > 0 &&
                     limits.device_watchdog_s > 0 && limits.tracking_timeout_s > 0 &&
                     limits.link_timeout_s > 0 && limits.max_base_force_n >= 0;
  if (!valid) throw std::invalid_argument("SafetySupervisor: limits must be positive and ordered");
}

bool SafetySupervisor::Refuse(std::string why, uint64_t* counter) {
  ++*counter;
  last_refusal_ = std::move(why);
  return false;
}

bool SafetySupervisor::StandingStill() const {
  return std::abs(device_.translation_speed_mm_s) < kStillTranslationMmS &&
         std::abs(device_.rotation_speed_rad_s) < kStillRotationRadS;
}

void SafetySupervisor::LatchFault(const std::string& why) {
  if (fault_.empty()) {
    ++counters_.faults;
    spdlog::error(
        "FAULT: {}; no motion until the device is back, an operator re-arms (HOME) and "
        "it is homed again",
        why);
    fault_ = why;
  }
  homing_ = Homing::kNeeded;
}

void SafetySupervisor::OnWriterChanged(CommandSource source) { have_seq_[Index(source)] = false; }

bool SafetySupervisor::OnCommand(const Command& command, double now_s) {
  const size_t who = Index(command.source);
  const bool from_operator = command.source == CommandSource::kOperator;
  // An older or repeated sequence number: a delayed or replayed command is never executed.
  if (have_seq_[who] && command.seq <= last_seq_[who]) {
    return Refuse(std::string(SourceName(command.source)) + " command seq " +
                      std::to_string(command.seq) + " is not newer than " +
                      std::to_string(last_seq_[who]),
                  &counters_.stale);
  }
  have_seq_[who] = true;
  last_seq_[who] = command.seq;

  // The e-stop is taken from anyone: stopping is always allowed.
  if (command.kind == CommandKind::kEstop) {
    RequestEstop(std::string("COMMAND_ESTOP from the ") + SourceName(command.source), now_s);
    last_executed_seq_ = command.seq;
    return true;
  }
  if (!from_operator && operator_in_control_) {
    return Refuse("policy command ignored: an operator has control until COMMAND_RELEASE",
                  &counters_.not_in_control);
  }
  switch (command.kind) {
    case CommandKind::kResetEstop:
      if (!from_operator) return Refuse("RESET_ESTOP from the policy", &counters_.refused);
      if (!estop_latched_) break;
      if (!StandingStill()) {
        return Refuse("RESET_ESTOP refused: the device is still moving", &counters_.refused);
      }
      spdlog::warn("e-stop reset by the operator");
      estop_latched_ = false;
      reset_to_send_ = true;
      awaiting_device_reset_ = true;
      reset_sent_s_ = now_s;
      break;
    case CommandKind::kRelease:
      // (A policy's RELEASE never gets here while an operator has control: the ownership rule
      // above refuses it. Without an operator in control it is only a stop.)
      if (operator_in_control_) spdlog::info("the operator gives control back to the policy");
      operator_in_control_ = false;
      // The policy starts from a stop: it must command afresh.
      kind_ = CommandKind::kStop;
      target_translation_mm_s_ = target_rotation_rad_s_ = 0;
      last_executed_seq_ = command.seq;
      return true;
    case CommandKind::kHome:
      if (estop_latched_) return Refuse("HOME refused: the e-stop is latched", &counters_.refused);
      if (!fault_.empty()) {
        if (!from_operator) {
          return Refuse("HOME from the policy cannot re-arm a fault", &counters_.refused);
        }
        if (!link_up_) {
          return Refuse("HOME refused: the device link is down (" + fault_ + ")",
                        &counters_.refused);
        }
        spdlog::warn("operator re-arms after the fault ({}); homing", fault_);
        fault_.clear();
      }
      homing_ = Homing::kRequested;
      home_to_send_ = true;
      break;
    case CommandKind::kVelocity:
    case CommandKind::kStop:
    case CommandKind::kEstop:
      break;
  }
  if (from_operator && !operator_in_control_) {
    spdlog::warn("an operator takes control: policy commands are ignored until COMMAND_RELEASE");
    operator_in_control_ = true;
  }
  ++counters_.commands;
  last_executed_seq_ = command.seq;
  last_command_s_ = now_s;
  have_command_ = true;
  if (command.kind != CommandKind::kVelocity) {
    kind_ = CommandKind::kStop;
    target_translation_mm_s_ = target_rotation_rad_s_ = 0;
    return true;
  }
  if (!std::isfinite(command.translation_mm_s) || !std::isfinite(command.rotation_rad_s)) {
    ++counters_.not_finite;
    spdlog::warn("{} command seq {}: a velocity that is not finite ({}, {}): stop",
                 SourceName(command.source), command.seq, command.translation_mm_s,
                 command.rotation_rad_s);
    kind_ = CommandKind::kStop;
    target_translation_mm_s_ = target_rotation_rad_s_ = 0;
    return true;
  }
  const double v = std::clamp(command.translation_mm_s, -limits_.max_translation_speed_mm_s,
                              limits_.max_translation_speed_mm_s);
  const double w = std::clamp(command.rotation_rad_s, -limits_.max_rotation_speed_rad_s,
                              limits_.max_rotation_speed_rad_s);
  if (v != command.translation_mm_s || w != command.rotation_rad_s) ++counters_.clamped;
  kind_ = CommandKind::kVelocity;
  target_translation_mm_s_ = v;
  target_rotation_rad_s_ = w;
  return true;
}

void SafetySupervisor::OnTracking(bool tip_valid, double now_s) {
  tracking_valid_ = tip_valid;
  last_tracking_s_ = now_s;
}

void SafetySupervisor::OnDeviceReport(const DeviceReport& report, double now_s) {
  device_ = report;
  last_report_s_ = now_s;
  link_up_ = true;
  if (awaiting_device_reset_) {
    if (!report.estop_latched) {
      awaiting_device_reset_ = false;
    } else if (now_s - reset_sent_s_ > kDeviceResetTimeoutS) {
      awaiting_device_reset_ = false;
      RequestEstop("the device did not clear its e-stop after the reset", now_s);
    }
  } else if (report.estop_latched && !estop_latched_) {
    RequestEstop("the device reports its e-stop", now_s);
  }
  if ((report.faults & ~kDeviceWatchdogBit) != 0) {
    char bits[16];
    std::snprintf(bits, sizeof bits, "0x%04x", report.faults);
    LatchFault(std::string("the device reports fault bits ") + bits);
  }
  if (limits_.max_base_force_n > 0 && report.force_valid &&
      std::abs(report.base_force_n) > limits_.max_base_force_n) {
    LatchFault("base force " + std::to_string(report.base_force_n) + " N above the limit of " +
               std::to_string(limits_.max_base_force_n) + " N");
  }
  // Homing counts only if the device was seen homing after it was asked to.
  if (homing_ == Homing::kRequested && !home_to_send_ && report.homing) homing_ = Homing::kRunning;
  if (homing_ == Homing::kRunning && !report.homing && report.homed) {
    spdlog::info("device homed");
    homing_ = Homing::kDone;
  }
  if (homing_ == Homing::kDone && !report.homed) {
    spdlog::warn("the device lost its home position: homing needed");
    homing_ = Homing::kNeeded;
  }
}

void SafetySupervisor::OnLinkLost(const std::string& why, double now_s) {
  (void)now_s;
  link_up_ = false;
  LatchFault("device link lost: " + why);
}

void SafetySupervisor::RequestEstop(const std::string& why, double now_s) {
  (void)now_s;
  if (!estop_latched_) {
    ++counters_.estops;
    spdlog::error("E-STOP: {}; latched until an operator's RESET_ESTOP while stopped", why);
  }
  estop_latched_ = true;
}

SafetyOutput SafetySupervisor::Update(double now_s) {
  const double dt = std::max(0.0, now_s - last_update_s_);
  last_update_s_ = now_s;
  if (link_up_ && now_s - last_report_s_ > limits_.link_timeout_s) {
    link_up_ = false;
    LatchFault("no device status for " + std::to_string(now_s - last_report_s_) + " s");
  }
  SafetyOutput out;
  auto stopped = [&](SafetyMode mode, DeviceAction action, std::string reason) {
    output_translation_mm_s_ = output_rotation_rad_s_ = 0;
    out.mode = mode;
    out.action = action;
    out.reason = std::move(reason);
    return out;
  };
  // 1, 2: latched states; the device brakes by itself (e-stop at once, STOP at its limit).
  if (estop_latched_) return stopped(SafetyMode::kEstop, DeviceAction::kEstop, "e-stop latched");
  if (reset_to_send_) {
    reset_to_send_ = false;
    return stopped(SafetyMode::kIdle, DeviceAction::kResetEstop, "e-stop reset");
  }
  if (awaiting_device_reset_)
    return stopped(SafetyMode::kIdle, DeviceAction::kStop, "waiting for the device's e-stop reset");
  // The reason tells the operator whether re-arming can work yet.
  if (!fault_.empty())
    return stopped(SafetyMode::kFault, DeviceAction::kStop,
                   fault_ + (link_up_ ? "; the device reports: an operator's COMMAND_HOME re-arms"
                                      : "; waiting for the device"));
  // 3. Homing.
  if (home_to_send_) {
    home_to_send_ = false;
    return stopped(SafetyMode::kHoming, DeviceAction::kHome, "homing");
  }
  if (homing_ == Homing::kRequested || homing_ == Homing::kRunning)
    return stopped(SafetyMode::kHoming, DeviceAction::kStop, "homing");

  // The target, after the rules that stop.
  double v = target_translation_mm_s_, w = target_rotation_rad_s_;
  SafetyMode stop_mode = SafetyMode::kIdle;
  std::string reason;
  bool stop_at_once = false;  // rules 4 and 5: no ramp (see the header, rule 9)
  auto stop_with = [&](SafetyMode mode, std::string why) {
    v = w = 0;
    if (reason.empty()) {
      stop_mode = mode;
      reason = std::move(why);
    }
  };
  if (homing_ != Homing::kDone && kind_ == CommandKind::kVelocity)
    stop_with(SafetyMode::kIdle, "not homed: send HOME first");
  // 4. Watchdog.
  const bool starved = have_command_ && now_s - last_command_s_ > limits_.watchdog_timeout_s;
  if (starved) {
    if (!in_watchdog_stop_) {
      ++counters_.watchdog_stops;
      spdlog::warn("watchdog: no command for {:.0f} ms: stopping",
                   1000 * (now_s - last_command_s_));
    }
    stop_with(SafetyMode::kWatchdogStop, "watchdog: no command");
    stop_at_once = true;
  }
  in_watchdog_stop_ = starved;
  // 5. Tracking loss stops the policy, not an operator (who may need to pull the wire back).
  const bool tracking_lost =
      limits_.stop_on_tracking_loss && !operator_in_control_ &&
      (!tracking_valid_ || now_s - last_tracking_s_ > limits_.tracking_timeout_s);
  if (tracking_lost && kind_ == CommandKind::kVelocity) {
    if (!in_tracking_stop_) {
      ++counters_.tracking_stops;
      spdlog::warn("tracking lost: stopping the policy's motion");
    }
    in_tracking_stop_ = true;
    stop_with(SafetyMode::kIdle, "tracking lost");
    stop_at_once = true;
  } else {
    in_tracking_stop_ = false;
  }
  // 8. Travel: towards a limit no faster than a stop at the limit allows if this is the last
  // set-point the device hears: it follows it for its own watchdog, then brakes. The braking
  // assumes 80 % of the acceleration limit. This bound does not depend on when the next tick
  // comes; it also covers this host's own braking ramp (one tick is far shorter).
  const double a = limits_.max_translation_acceleration_mm_s2;
  // Where the carriage is now: the last report (up to a status period old) carried forward at
  // its speed.
  const double x =
      device_.inserted_mm + device_.translation_speed_mm_s * std::max(0.0, now_s - last_report_s_);
  const double reaction_s =
      std::max(limits_.device_watchdog_s + kDeviceWatchdogToBrakingS, std::max(dt, 1e-3));
  // The curve only approaches zero; a speed the device counts as standing still is none, so
  // the wire stops (about 0.013 mm short of the limit by default) instead of creeping forever.
  auto towards_max = [&](double distance_mm) {
    const double v_max = StoppingSpeed(distance_mm, kBrakingShare * a, reaction_s);
    return v_max < kStillTranslationMmS ? 0.0 : v_max;
  };
  if (v > 0) v = std::min(v, towards_max(limits_.max_travel_mm - x));
  if (v < 0) v = std::max(v, -towards_max(x - limits_.min_travel_mm));
  if (reason.empty() && v != target_translation_mm_s_) reason = "travel limit";
  // 9. Acceleration (a stop of rule 4 or 5 is handed to the device's own braking at once).
  output_translation_mm_s_ = stop_at_once ? 0.0 : Ramp(output_translation_mm_s_, v, a * dt);
  output_rotation_rad_s_ =
      stop_at_once ? 0.0
                   : Ramp(output_rotation_rad_s_, w, limits_.max_rotation_acceleration_rad_s2 * dt);
  // The travel rule holds for the ramped set-point too: the ramp never carries past a limit.
  if (output_translation_mm_s_ > 0)
    output_translation_mm_s_ =
        std::min(output_translation_mm_s_, towards_max(limits_.max_travel_mm - x));
  if (output_translation_mm_s_ < 0)
    output_translation_mm_s_ =
        std::max(output_translation_mm_s_, -towards_max(x - limits_.min_travel_mm));

  const bool moving = output_translation_mm_s_ != 0 || output_rotation_rad_s_ != 0;
  out.translation_mm_s = output_translation_mm_s_;
  out.rotation_rad_s = output_rotation_rad_s_;
  out.action = moving ? DeviceAction::kVelocity : DeviceAction::kStop;
  out.mode =
      moving ? (reason.empty() || stop_mode == SafetyMode::kIdle ? SafetyMode::kMoving : stop_mode)
             : stop_mode;
  out.reason = reason;
  return out;
}

}  // namespace gw::manipulator
