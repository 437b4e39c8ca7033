#include "manipulator_agent/device/device_firmware.h"

#include <cmath>

namespace gw::manipulator {

using protocol::DeviceMode;
using protocol::Frame;
using protocol::MessageType;
using protocol::NakReason;

DeviceFirmware::DeviceFirmware(std::unique_ptr<MotionModel> motion,
                               const FirmwareSettings& settings, int64_t now_ms)
    : motion_(std::move(motion)),
      settings_(settings),
      last_rx_ms_(now_ms),
      last_tick_ms_(now_ms),
      last_status_ms_(now_ms) {}

void DeviceFirmware::Send(const Frame& frame) {
  if (silent_) return;
  const std::vector<uint8_t> bytes = protocol::EncodeFrame(frame);
  if (garbage_) {  // a broken device: the right length, the wrong bytes
    for (uint8_t b : bytes) output_.push_back(static_cast<uint8_t>(b ^ 0x5C));
    return;
  }
  output_.insert(output_.end(), bytes.begin(), bytes.end());
}

void DeviceFirmware::Ack(uint16_t seq) {
  ++counters_.acks;
  Send(protocol::MakeAck(device_seq_++, seq));
}

void DeviceFirmware::Nak(uint16_t seq, NakReason reason) {
  ++counters_.naks;
  Send(protocol::MakeNak(device_seq_++, seq, reason));
}

std::vector<uint8_t> DeviceFirmware::TakeOutput() {
  std::vector<uint8_t> out;
  out.swap(output_);
  return out;
}

uint16_t DeviceFirmware::faults() const {
  uint16_t bits = latched_faults_ | injected_faults_;
  if (watchdog_expired_) bits |= protocol::fault_bit::kWatchdog;
  return bits;
}

protocol::StatusPayload DeviceFirmware::Status(int64_t now_ms) const {
  const MotionState m = motion_->State();
  protocol::StatusPayload s;
  s.device_time_ms = static_cast<uint32_t>(now_ms);
  s.mode = mode_;
  s.flags = static_cast<uint8_t>((homed_ ? protocol::status_flag::kHomed : 0) |
                                 (estop_latched_ ? protocol::status_flag::kEstopLatched : 0) |
                                 (m.at_min_switch ? protocol::status_flag::kLimitMin : 0) |
                                 (m.at_max_switch ? protocol::status_flag::kLimitMax : 0) |
                                 (m.force_valid ? protocol::status_flag::kForceValid : 0));
  s.faults = faults();
  s.inserted_mm = static_cast<float>(m.inserted_mm);
  s.rotation_rad = static_cast<float>(m.rotation_rad);
  s.translation_speed_mm_s = static_cast<float>(m.translation_speed_mm_s);
  s.rotation_speed_rad_s = static_cast<float>(m.rotation_speed_rad_s);
  s.base_force_n = static_cast<float>(m.base_force_n);
  s.last_host_seq = last_host_seq_;
  return s;
}

void DeviceFirmware::Receive(const uint8_t* data, size_t size, int64_t now_ms) {
  decoder_.Feed(data, size, now_ms);
  while (auto frame = decoder_.Next(now_ms)) Handle(*frame, now_ms);
}

void DeviceFirmware::Handle(const Frame& frame, int64_t now_ms) {
  ++counters_.frames;
  last_rx_ms_ = now_ms;  // any frame with a good CRC feeds the watchdog
  const int expected = protocol::PayloadBytes(frame.type);
  if (expected < 0 || frame.type >= 0x80) return Nak(frame.seq, NakReason::kType);
  if (static_cast<int>(frame.payload.size()) != expected) {
    return Nak(frame.seq, NakReason::kLength);
  }
  const auto type = static_cast<MessageType>(frame.type);
  if (type == MessageType::kHello) {
    have_last_ = false;
  } else if (have_last_) {
    switch (protocol::CompareSeq(frame.seq, last_host_seq_)) {
      case protocol::SeqOrder::kSame:  // a retransmission: the same answer, not executed again
        ++counters_.retransmissions;
        if (type == MessageType::kStatusRequest) {
          Send(protocol::MakeStatus(device_seq_++, Status(now_ms)));
        } else if (last_was_nak_) {
          Nak(frame.seq, last_nak_);
        } else {
          Ack(frame.seq);
        }
        return;
      case protocol::SeqOrder::kOlder:
        ++counters_.stale;
        return Nak(frame.seq, NakReason::kStaleSeq);
      case protocol::SeqOrder::kNewer:
        break;
    }
  }
  have_last_ = true;
  last_host_seq_ = frame.seq;
  last_type_ = frame.type;
  Execute(frame, now_ms);
}

void DeviceFirmware::Execute(const Frame& frame, int64_t now_ms) {
  ++counters_.executed;
  last_was_nak_ = false;
  auto refuse = [&](NakReason reason) {
    last_was_nak_ = true;
    last_nak_ = reason;
    Nak(frame.seq, reason);
  };
  const bool faulted = (latched_faults_ | injected_faults_) != 0;
  switch (static_cast<MessageType>(frame.type)) {
    case MessageType::kHello: {
      motion_->SetTarget(0, 0);
      protocol::HelloReplyPayload reply;
      reply.watchdog_ms = settings_.watchdog_ms;
      reply.max_translation_speed_mm_s = static_cast<float>(settings_.max_translation_speed_mm_s);
      reply.max_rotation_speed_rad_s = static_cast<float>(settings_.max_rotation_speed_rad_s);
      reply.travel_min_mm = static_cast<float>(settings_.travel_min_mm);
      reply.travel_max_mm = static_cast<float>(settings_.travel_max_mm);
      reply.capabilities = settings_.force_sensor ? 1 : 0;
      Send(protocol::MakeHelloReply(device_seq_++, reply));
      return;
    }
    case MessageType::kStatusRequest:
      Send(protocol::MakeStatus(device_seq_++, Status(now_ms)));
      return;
    case MessageType::kSetWatchdog: {
      const uint16_t ms = *protocol::ParseSetWatchdog(frame);
      if (ms < 20 || ms > 2000) return refuse(NakReason::kRange);
      settings_.watchdog_ms = ms;
      return Ack(frame.seq);
    }
    case MessageType::kHome:
      if (estop_latched_) return refuse(NakReason::kState);
      latched_faults_ = 0;  // HOME is the way out of FAULT
      injected_faults_ = 0;
      homed_ = false;
      motion_->StartHoming();
      mode_ = DeviceMode::kHoming;
      return Ack(frame.seq);
    case MessageType::kStop:
      ++counters_.stops;
      last_set_point_ = {};
      motion_->SetTarget(0, 0);
      watchdog_expired_ = false;
      if (mode_ == DeviceMode::kMoving || mode_ == DeviceMode::kWatchdogStop)
        mode_ = DeviceMode::kIdle;
      return Ack(frame.seq);
    case MessageType::kEstop:
      ++counters_.estops;
      motion_->Estop();
      estop_latched_ = true;
      mode_ = DeviceMode::kEstop;
      return Ack(frame.seq);
    case MessageType::kResetEstop: {
      const MotionState m = motion_->State();
      if (std::abs(m.translation_speed_mm_s) > 0.01 || std::abs(m.rotation_speed_rad_s) > 0.01)
        return refuse(NakReason::kState);
      estop_latched_ = false;
      mode_ = faulted ? DeviceMode::kFault : DeviceMode::kIdle;
      return Ack(frame.seq);
    }
    case MessageType::kVelocity: {
      const protocol::VelocityPayload v = *protocol::ParseVelocity(frame);
      if (!homed_ || estop_latched_ || faulted || motion_->homing()) {
        motion_->SetTarget(0, 0);
        return refuse(NakReason::kState);
      }
      const bool finite = std::isfinite(v.translation_mm_s) && std::isfinite(v.rotation_rad_s);
      if (!finite || std::abs(v.translation_mm_s) > 1.1 * settings_.max_translation_speed_mm_s ||
          std::abs(v.rotation_rad_s) > 1.1 * settings_.max_rotation_speed_rad_s) {
        motion_->SetTarget(0, 0);
        return refuse(NakReason::kRange);
      }
      ++counters_.velocities;
      last_velocity_ = last_set_point_ = v;
      motion_->SetTarget(v.translation_mm_s, v.rotation_rad_s);
      watchdog_expired_ = false;
      mode_ = DeviceMode::kMoving;
      return Ack(frame.seq);
    }
    default:
      return refuse(NakReason::kType);
  }
}

void DeviceFirmware::Tick(int64_t now_ms) {
  const double dt_s = static_cast<double>(now_ms - last_tick_ms_) / 1000.0;
  last_tick_ms_ = now_ms;
  // The device watchdog: a quiet host means a stop.
  if (!watchdog_expired_ && now_ms - last_rx_ms_ > settings_.watchdog_ms &&
      (mode_ == DeviceMode::kMoving)) {
    ++counters_.watchdog_stops;
    watchdog_expired_ = true;
    motion_->SetTarget(0, 0);
    mode_ = DeviceMode::kWatchdogStop;
  }
  if (dt_s > 0) motion_->Step(dt_s);
  const MotionState m = motion_->State();
  if (mode_ == DeviceMode::kHoming && !motion_->homing()) {
    homed_ = true;
    mode_ = DeviceMode::kIdle;
  }
  // A hard limit switch reached while moving towards it is a fault (the host's soft limits lie
  // inside); leaving a switch (after homing) is not.
  const double toward = last_velocity_.translation_mm_s;
  if (mode_ == DeviceMode::kMoving &&
      ((m.at_min_switch && toward < 0) || (m.at_max_switch && toward > 0))) {
    latched_faults_ |= protocol::fault_bit::kHardLimit;
    motion_->SetTarget(0, 0);
  }
  if ((latched_faults_ | injected_faults_) != 0 && mode_ != DeviceMode::kEstop &&
      mode_ != DeviceMode::kHoming) {
    if (mode_ != DeviceMode::kFault) motion_->SetTarget(0, 0);
    mode_ = DeviceMode::kFault;
  }
  if (now_ms - last_status_ms_ >= settings_.status_period_ms) {
    last_status_ms_ = now_ms;
    Send(protocol::MakeStatus(device_seq_++, Status(now_ms)));
  }
}

}  // namespace gw::manipulator
