#include "manipulator_agent/node/manipulator_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <thread>

#include "deploy/runtime/realtime_scheduling.h"
#include "deploy/runtime/sample_stats.h"
#include "idl/dds/participant.h"
#include "manipulator_agent/backend/device_client.h"
#include "manipulator_agent/backend/serial_port.h"
#include "manipulator_agent/backend/simulated_link.h"
#include "manipulator_agent/safety/safety_supervisor.h"

namespace gw::manipulator {

namespace {

using Clock = std::chrono::steady_clock;
namespace tb = gw::tb::v2;

// How often a lost device is looked for again.
constexpr double kReconnectPeriodS = 0.5;

std::unique_ptr<ByteLink> OpenLink(const gw::config::ManipulatorAgentConfig& config) {
  if (config.backend() == gw::config::ManipulatorAgentConfig::SERIAL)
    return std::make_unique<SerialPort>(config.serial_device(), config.baud_rate());
  RampMotionSettings motion;
  FirmwareSettings firmware;
  firmware.travel_min_mm = config.limits().min_travel_mm();
  firmware.travel_max_mm = config.limits().max_travel_mm();
  return std::make_unique<SimulatedLink>(motion, firmware);
}

Command ToCommand(const tb::ManipulatorCommand& c) {
  Command command;
  command.seq = c.seq();
  command.source = c.source() == "policy" ? CommandSource::kPolicy : CommandSource::kOperator;
  command.translation_mm_s = c.translation_mm_s();
  command.rotation_rad_s = c.rotation_rad_s();
  switch (c.mode()) {
    case tb::COMMAND_VELOCITY:
      command.kind = CommandKind::kVelocity;
      break;
    case tb::COMMAND_HOME:
      command.kind = CommandKind::kHome;
      break;
    case tb::COMMAND_RESET_ESTOP:
      command.kind = CommandKind::kResetEstop;
      break;
    case tb::COMMAND_ESTOP:
      command.kind = CommandKind::kEstop;
      break;
    case tb::COMMAND_RELEASE:
      command.kind = CommandKind::kRelease;
      break;
    case tb::COMMAND_STOP:
    default:
      command.kind = CommandKind::kStop;
      break;
  }
  return command;
}

tb::ManipulatorMode ToMode(SafetyMode mode) {
  switch (mode) {
    case SafetyMode::kIdle:
      return tb::MANIPULATOR_IDLE;
    case SafetyMode::kHoming:
      return tb::MANIPULATOR_HOMING;
    case SafetyMode::kMoving:
      return tb::MANIPULATOR_MOVING;
    case SafetyMode::kWatchdogStop:
      return tb::MANIPULATOR_WATCHDOG_STOP;
    case SafetyMode::kEstop:
      return tb::MANIPULATOR_ESTOP;
    case SafetyMode::kFault:
      return tb::MANIPULATOR_FAULT;
  }
  return tb::MANIPULATOR_FAULT;
}

}  // namespace

void RunManipulatorNode(const ManipulatorNodeOptions& options) {
  const auto& config = options.config;
  // Before the participant: its threads inherit the scheduling policy from this one.
  const gw::deploy::RealtimeResult realtime =
      gw::deploy::RequestRealtimeScheduling(config.realtime_priority());
  if (!realtime.refused.empty())
    spdlog::warn("real-time scheduling: {} refused; {}", realtime.refused,
                 realtime.scheduled ? "SCHED_FIFO granted" : "running under the normal scheduler");
  gw::dds::Participant participant(gw::dds::ParticipantOptionsFor(config.dds(), "manipulator"));
  auto commands = participant.MakeReader<tb::ManipulatorCommand>();
  auto tracking = participant.MakeReader<tb::TrackingPoints>();
  auto state_writer = participant.MakeWriter<tb::ManipulatorState>();

  const auto start = Clock::now();
  auto now_s = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  auto now_ms = [&] { return static_cast<int64_t>(now_s() * 1000.0); };
  const SafetyLimits limits = SafetyLimitsFromConfig(config);
  SafetySupervisor safety(limits, now_s());
  std::unique_ptr<ByteLink> link = OpenLink(config);
  DeviceClientSettings client_settings;
  client_settings.device_watchdog_ms =
      static_cast<uint16_t>(std::lround(config.device_watchdog_s() * 1000));
  client_settings.keepalive_ms = std::max<int64_t>(1, client_settings.device_watchdog_ms / 5);
  auto client = std::make_unique<DeviceClient>(*link, client_settings);
  client->Start(now_ms());
  spdlog::info(
      "manipulator on {}: limits {} mm/s, {} rad/s, {} mm/s^2, travel {}..{} mm, "
      "watchdog {} s; SCHED_FIFO {}, memory {}; publishing gw/tb/ManipulatorState every {} s "
      "on domain {}",
      link->Describe(), limits.max_translation_speed_mm_s, limits.max_rotation_speed_rad_s,
      limits.max_translation_acceleration_mm_s2, limits.min_travel_mm, limits.max_travel_mm,
      limits.watchdog_timeout_s,
      realtime.scheduled ? std::to_string(config.realtime_priority()) : std::string("off"),
      realtime.memory_locked ? "locked" : "not locked", config.state_period_s(),
      participant.domain_id());

  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(config.control_period_s()));
  auto next_tick = Clock::now();
  double next_state_s = 0;
  int64_t last_report_ms = -1;
  bool link_reported_lost = false;
  double next_reconnect_s = 0;
  int reopened_since_report = 0;
  SafetyOutput out;
  tb::ManipulatorState state;
  while (!options.stop_requested()) {
    // Wait on the commands, at most a millisecond: a command is acted on when it arrives, not at
    // the next tick (the command-to-device latency is one of the safety layer's figures); the
    // device's frames, which come every few tens of milliseconds, are read without waiting.
    const bool command_signalled = commands.WaitForData(std::chrono::milliseconds(1));
    client->Poll(now_ms(), 0);
    const double t = now_s();
    bool act = Clock::now() >= next_tick;
    if (client->report() && client->report_ms() != last_report_ms) {
      last_report_ms = client->report_ms();
      safety.OnDeviceReport(*client->report(), t);
      reopened_since_report = 0;
    }
    if (client->link_lost() && !link_reported_lost) {
      link_reported_lost = true;
      safety.OnLinkLost(client->lost_reason(), t);
      act = true;
      next_reconnect_s = t + kReconnectPeriodS;
    }
    // A lost device is looked for again (the port reopened, the handshake redone); once it
    // reports, the link is up, and the fault stays latched until an operator re-arms.
    if (link_reported_lost && t >= next_reconnect_s) {
      next_reconnect_s = t + kReconnectPeriodS;
      try {
        std::unique_ptr<ByteLink> reopened = OpenLink(config);  // throws while the port is gone
        client.reset();                                         // it refers to the old link
        link = std::move(reopened);
        client = std::make_unique<DeviceClient>(*link, client_settings);
        client->Start(now_ms());
        link_reported_lost = false;
        last_report_ms = -1;
        // Once per outage: a port that opens but stays silent is reopened every period.
        if (reopened_since_report++ == 0)
          spdlog::warn(
              "device link reopened on {}; waiting for its status, then an operator's "
              "COMMAND_HOME re-arms",
              link->Describe());
      } catch (const LinkError& e) {
        spdlog::debug("device still gone: {}", e.what());
      }
    }
    bool command_taken = false;
    while (auto sample = commands.TakeNext()) {
      command_taken = true;
      Command command = ToCommand(*sample);
      if (command.seq == 1) safety.OnWriterChanged(command.source);
      if (!safety.OnCommand(command, t)) {
        spdlog::warn("command seq {} from {} refused: {}", sample->seq(), sample->source(),
                     safety.last_refusal());
      }
      act = true;
    }
    while (auto points = tracking.TakeNext()) safety.OnTracking(points->tip_valid(), t);
    if (safety.WatchdogDue(t)) act = true;
    if (options.local_estop_requested()) {
      safety.RequestEstop("local e-stop (SIGUSR1)", t);
      act = true;
    }
    if (act) {
      if (Clock::now() >= next_tick) {
        next_tick += period;
        if (next_tick < Clock::now()) next_tick = Clock::now() + period;
      }
      out = safety.Update(t);
      client->Command(out.action, out.translation_mm_s, out.rotation_rad_s, now_ms());
    }
    // A reader that signals data it then does not hand out (a sample of a writer without
    // ownership, one past its lifespan) must not turn the wait into a spin at real-time priority.
    if (command_signalled && !command_taken)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    // After the device's set-point, so that publishing never delays a command.
    if (t >= next_state_s) {
      // On the period's grid, so that a late loop does not stretch the period.
      next_state_s = std::max(next_state_s + config.state_period_s(), t - config.state_period_s());
      const DeviceReport report = client->report().value_or(DeviceReport{});
      state.last_command_seq(safety.last_executed_seq());
      state.stamp_s(gw::deploy::EpochSeconds());
      state.mode(ToMode(out.mode));
      state.homed(report.homed);
      state.estop_latched(safety.estop_latched());
      state.inserted_mm(static_cast<float>(report.inserted_mm));
      state.rotation_rad(static_cast<float>(report.rotation_rad));
      state.translation_speed_mm_s(static_cast<float>(report.translation_speed_mm_s));
      state.rotation_speed_rad_s(static_cast<float>(report.rotation_speed_rad_s));
      state.fault(safety.fault());
      state.reason(out.reason);
      state.operator_in_control(safety.operator_in_control());
      state.clamped_commands(safety.counters().clamped);
      const auto& c = safety.counters();
      state.refused_commands(c.stale + c.not_in_control + c.refused);
      state_writer.Write(state);
    }
  }
  // Leave the wire standing.
  client->Command(DeviceAction::kStop, 0, 0, now_ms());
  client->Poll(now_ms(), 20);
  spdlog::info(
      "manipulator stopped ({} commands, {} clamped, {} watchdog stops, {} faults, {} "
      "e-stops)",
      safety.counters().commands, safety.counters().clamped, safety.counters().watchdog_stops,
      safety.counters().faults, safety.counters().estops);
}

}  // namespace gw::manipulator
