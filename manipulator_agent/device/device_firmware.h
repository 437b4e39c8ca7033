// The device side of docs/device_protocol.md: what a manipulator's firmware does with the
// frames it receives, over a MotionModel. gw-device-emu runs it on a pseudo-terminal, the
// simulated backend in-process; a firmware author can read it as a reference.
//
// Bytes in (Receive), time advanced (Tick: motion, the device watchdog, STATUS every
// status_period_ms), bytes out (TakeOutput). Faults can be injected to test the host: fault
// bits, garbage instead of answers, silence.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "manipulator_agent/device/motion_model.h"
#include "manipulator_agent/protocol/frame_codec.h"
#include "manipulator_agent/protocol/messages.h"

namespace gw::manipulator {

struct FirmwareSettings {
  uint16_t watchdog_ms = 250;
  int64_t status_period_ms = 10;
  double max_translation_speed_mm_s = 20;  // reported in HELLO_REPLY; RANGE above 110 %
  double max_rotation_speed_rad_s = 12.5;
  double travel_min_mm = 0;
  double travel_max_mm = 300;
  bool force_sensor = false;
};

struct FirmwareCounters {
  uint64_t frames = 0, acks = 0, naks = 0, executed = 0, retransmissions = 0, stale = 0;
  uint64_t velocities = 0, stops = 0, watchdog_stops = 0, estops = 0;
};

class DeviceFirmware {
 public:
  DeviceFirmware(std::unique_ptr<MotionModel> motion, const FirmwareSettings& settings,
                 int64_t now_ms);

  void Receive(const uint8_t* data, size_t size, int64_t now_ms);
  void Tick(int64_t now_ms);
  // The bytes to send since the last call.
  std::vector<uint8_t> TakeOutput();

  // Fault injection.
  void InjectFaults(uint16_t bits) { injected_faults_ |= bits; }
  void AnswerGarbage(bool on) { garbage_ = on; }
  void Silence(bool on) { silent_ = on; }

  protocol::DeviceMode mode() const { return mode_; }
  MotionState motion() const { return motion_->State(); }
  MotionModel& motion_model() { return *motion_; }
  const FirmwareCounters& counters() const { return counters_; }
  const protocol::DecoderCounters& decoder_counters() const { return decoder_.counters(); }
  // The last VELOCITY executed, for benchmarks: its values and when its last byte arrived.
  protocol::VelocityPayload last_velocity() const { return last_velocity_; }
  // The host's last executed set-point: its last velocity frame, or 0 after a STOP (counted in
  // counters().stops). What a log of the set-points the device followed records.
  protocol::VelocityPayload last_set_point() const { return last_set_point_; }
  bool estop_latched() const { return estop_latched_; }

 private:
  void Handle(const protocol::Frame& frame, int64_t now_ms);
  void Execute(const protocol::Frame& frame, int64_t now_ms);
  void Send(const protocol::Frame& frame);
  void Ack(uint16_t seq);
  void Nak(uint16_t seq, protocol::NakReason reason);
  protocol::StatusPayload Status(int64_t now_ms) const;
  uint16_t faults() const;

  std::unique_ptr<MotionModel> motion_;
  FirmwareSettings settings_;
  protocol::FrameDecoder decoder_;
  std::vector<uint8_t> output_;
  uint16_t device_seq_ = 0;
  bool have_last_ = false;
  uint16_t last_host_seq_ = 0;
  uint8_t last_type_ = 0;
  bool last_was_nak_ = false;
  protocol::NakReason last_nak_ = protocol::NakReason::kState;
  protocol::DeviceMode mode_ = protocol::DeviceMode::kIdle;
  bool homed_ = false, estop_latched_ = false, watchdog_expired_ = false;
  uint16_t latched_faults_ = 0, injected_faults_ = 0;
  int64_t last_rx_ms_, last_tick_ms_, last_status_ms_;
  bool garbage_ = false, silent_ = false;
  protocol::VelocityPayload last_velocity_;
  protocol::VelocityPayload last_set_point_;
  FirmwareCounters counters_;
};

}  // namespace gw::manipulator
