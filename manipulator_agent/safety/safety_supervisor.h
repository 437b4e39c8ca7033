// The host safety layer: between whoever commands (the policy, an operator) and the device.
// Every command and every report passes through it, and the device gets only what it allows.
// It knows nothing of DDS, the policy or the device's transport; time is given, never read, so
// every rule is tested with its timing.
//
// The rules, in the order they are applied to each control tick's set-point:
//   1. E-stop: latched by RequestEstop (an operator's COMMAND_ESTOP, a local key or signal) or
//      by the device reporting it; the device gets ESTOP; cleared only by an operator's
//      RESET_ESTOP while the device stands still.
//   2. Fault: a device fault bit, a lost device link (no status for link_timeout_s, or the port
//      gone), or a base force above max_base_force_n: latched FAULT, the device gets STOP, and
//      nothing moves until the link is back, an operator re-arms (COMMAND_HOME) and the device
//      is homed again.
//   3. Homing: no motion before the device reports homed, after start-up and after any fault.
//   4. Watchdog: no valid command for watchdog_timeout_s -> STOP at once (mode WATCHDOG_STOP)
//      until commands resume.
//   5. Tracking loss (stop_on_tracking_loss): TrackingPoints with tip_valid false, or none for
//      tracking_timeout_s -> STOP at once until tracking is valid again.
//   6. Who commands: an operator's command takes control from the policy at once; the policy's
//      commands are then ignored (counted) until the operator gives control back
//      (COMMAND_RELEASE). The policy cannot take control back by itself.
//   7. Values: a NaN or infinite velocity is a stop (logged, counted); speeds are clamped to the
//      limits (counted).
//   8. Travel: the inserted length stays within [min_travel_mm, max_travel_mm], whatever the
//      host's timing: towards a limit the speed is cut so that the device stops at the limit
//      even if this host falls silent now, the device going on at the last set-point for its
//      own watchdog (device_watchdog_s, plus the protocol's 10 ms to start braking) and then
//      braking. A host stall (load, a debugger, SIGSTOP) so costs time near a limit, never the
//      limit. Away from a limit motion is free.
//   9. Acceleration: the set-point changes by at most the acceleration limit times the tick:
//      motion the commander asks for, its stops included, is a controlled ramp. The stops of
//      rules 4 and 5, whose commander is gone or blind, are not ramped: the device gets STOP
//      at once and brakes at its own rated deceleration (the e-stop brakes harder still), so
//      the wire stands within the timeout plus the device's braking time, not a ramp later.
// The limits are copied once at construction and are const: nothing widens them at run time.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "idl/config/manipulator_agent.pb.h"

namespace gw::manipulator {

struct SafetyLimits {
  double max_translation_speed_mm_s = 0;
  double max_rotation_speed_rad_s = 0;
  double max_translation_acceleration_mm_s2 = 0;
  double max_rotation_acceleration_rad_s2 = 0;
  double min_travel_mm = 0;
  double max_travel_mm = 0;
  double watchdog_timeout_s = 0;
  // The device's own watchdog (SET_WATCHDOG): how long it follows the last set-point when the
  // host is quiet. The travel rule's reaction time.
  double device_watchdog_s = 0.25;
  bool stop_on_tracking_loss = true;
  double tracking_timeout_s = 0.267;  // the TrackingPoints deadline: two frame periods
  double link_timeout_s = 0.1;        // five device status periods
  double max_base_force_n = 0;        // 0: no force limit
};

// The limits of a checked agent config.
SafetyLimits SafetyLimitsFromConfig(const gw::config::ManipulatorAgentConfig& config);

enum class CommandSource { kPolicy, kOperator };

enum class CommandKind {
  kVelocity,    // follow the velocities
  kStop,        // decelerate to zero and hold
  kHome,        // run the homing sequence; from an operator, also re-arms after a fault
  kResetEstop,  // operator only: clear a latched e-stop while stopped
  kEstop,       // latch the e-stop
  kRelease,     // operator only: give control back to the policy
};

struct Command {
  uint64_t seq = 0;  // grows by one per command of its writer
  CommandSource source = CommandSource::kPolicy;
  CommandKind kind = CommandKind::kStop;
  double translation_mm_s = 0;
  double rotation_rad_s = 0;
};

// What the device reported last.
struct DeviceReport {
  bool homed = false;
  bool homing = false;
  bool estop_latched = false;
  uint16_t faults = 0;  // device fault bits (docs/device_protocol.md); the watchdog bit ignored
  double inserted_mm = 0;
  double rotation_rad = 0;
  double translation_speed_mm_s = 0;
  double rotation_speed_rad_s = 0;
  bool force_valid = false;
  double base_force_n = 0;
};

enum class SafetyMode { kIdle, kHoming, kMoving, kWatchdogStop, kEstop, kFault };
std::string SafetyModeName(SafetyMode mode);

// What the device is to do this tick.
enum class DeviceAction { kVelocity, kStop, kEstop, kHome, kResetEstop };

struct SafetyOutput {
  SafetyMode mode = SafetyMode::kIdle;
  DeviceAction action = DeviceAction::kStop;
  double translation_mm_s = 0;  // the set-point, for kVelocity
  double rotation_rad_s = 0;
  std::string reason;  // why it is not following the command ("" while it is)
};

struct SafetyCounters {
  uint64_t commands = 0;        // taken
  uint64_t clamped = 0;         // with a speed cut to its limit
  uint64_t not_finite = 0;      // NaN or infinite velocities, taken as stops
  uint64_t stale = 0;           // a seq not newer than its writer's last: ignored
  uint64_t not_in_control = 0;  // policy commands while an operator has control
  uint64_t refused = 0;         // operator-only kinds from the policy, or not allowed now
  uint64_t watchdog_stops = 0;
  uint64_t tracking_stops = 0;
  uint64_t faults = 0;
  uint64_t estops = 0;
};

class SafetySupervisor {
 public:
  explicit SafetySupervisor(const SafetyLimits& limits, double now_s);

  // A command from a writer. Returns false, with the reason in last_refusal(), if it is not
  // taken (stale, not in control, not allowed).
  bool OnCommand(const Command& command, double now_s);
  void OnTracking(bool tip_valid, double now_s);
  void OnDeviceReport(const DeviceReport& report, double now_s);
  // A new writer of that source joined (a restarted process numbers its commands from the
  // start again): its sequence numbers are taken afresh.
  void OnWriterChanged(CommandSource source);
  // The device link is gone (the port closed, the device stopped answering).
  void OnLinkLost(const std::string& why, double now_s);
  void RequestEstop(const std::string& why, double now_s);

  // The device's set-point for the tick ending at now_s, after every rule.
  SafetyOutput Update(double now_s);
  // True once the watchdog has expired and no Update has acted on it yet: a caller that ticks
  // coarsely calls Update at once, so the stop starts at the timeout, not up to a tick later.
  bool WatchdogDue(double now_s) const {
    return have_command_ && !in_watchdog_stop_ &&
           now_s - last_command_s_ > limits_.watchdog_timeout_s;
  }

  const SafetyLimits& limits() const { return limits_; }
  const SafetyCounters& counters() const { return counters_; }
  bool operator_in_control() const { return operator_in_control_; }
  bool estop_latched() const { return estop_latched_; }
  bool fault_latched() const { return !fault_.empty(); }
  const std::string& fault() const { return fault_; }
  const std::string& last_refusal() const { return last_refusal_; }
  uint64_t last_executed_seq() const { return last_executed_seq_; }

 private:
  enum class Homing { kNeeded, kRequested, kRunning, kDone };
  void LatchFault(const std::string& why);
  bool Refuse(std::string why, uint64_t* counter);
  bool StandingStill() const;

  const SafetyLimits limits_;
  // The command being followed.
  CommandKind kind_ = CommandKind::kStop;
  double target_translation_mm_s_ = 0, target_rotation_rad_s_ = 0;
  double last_command_s_;
  bool have_command_ = false;
  uint64_t last_executed_seq_ = 0;
  bool have_seq_[2] = {false, false};
  uint64_t last_seq_[2] = {0, 0};  // per source
  bool operator_in_control_ = false;
  // Homing counts once the device was seen homing after HOME was sent, then homed.
  Homing homing_ = Homing::kNeeded;
  bool home_to_send_ = false;
  // An operator's e-stop reset goes to the device too; until the device reports its latch
  // clear (or kDeviceResetTimeoutS passed: then it latches again), its latch is not ours.
  bool reset_to_send_ = false;
  bool awaiting_device_reset_ = false;
  double reset_sent_s_ = 0;
  // Latches.
  bool estop_latched_ = false;
  std::string fault_;
  // Inputs.
  DeviceReport device_;
  double last_report_s_;
  bool link_up_ = false;
  bool tracking_valid_ = false;
  double last_tracking_s_;
  // The set-point last sent, for the acceleration limit.
  double output_translation_mm_s_ = 0, output_rotation_rad_s_ = 0;
  double last_update_s_;
  bool in_watchdog_stop_ = false, in_tracking_stop_ = false;
  SafetyCounters counters_;
  std::string last_refusal_;
};

}  // namespace gw::manipulator
