#include "manipulator_agent/backend/device_client.h"

#include <spdlog/spdlog.h>

namespace gw::manipulator {

using protocol::Frame;
using protocol::MessageType;

DeviceClient::DeviceClient(ByteLink& link, const DeviceClientSettings& settings)
    : link_(link), settings_(settings) {}

void DeviceClient::Lose(const std::string& why) {
  if (lost_.empty()) {
    lost_ = why;
    spdlog::error("device link lost: {}", why);
  }
  ready_ = false;
}

void DeviceClient::Transmit(Frame frame, int64_t now_ms) {
  if (link_lost()) return;
  frame.seq = next_seq_++;
  // A frame that replaces an unanswered one keeps the clock running: a device that answers
  // nothing is lost however often the host sends.
  if (!pending_) unanswered_since_ms_ = now_ms;
  pending_ = frame;
  pending_sent_ms_ = now_ms;
  pending_attempts_ = 0;
  try {
    const std::vector<uint8_t> bytes = protocol::EncodeFrame(frame);
    link_.Write(bytes.data(), bytes.size());
    ++counters_.sent;
  } catch (const LinkError& e) {
    Lose(e.what());
  }
}

void DeviceClient::Resend(int64_t now_ms) {
  if (!pending_ || link_lost()) return;
  if (pending_attempts_ >= settings_.max_retransmissions) {
    Lose(protocol::TypeName(pending_->type) + " seq " + std::to_string(pending_->seq) +
         " not acknowledged after " + std::to_string(settings_.max_retransmissions) +
         " retransmissions");
    return;
  }
  if (now_ms - unanswered_since_ms_ >
      settings_.ack_timeout_ms * (settings_.max_retransmissions + 1)) {
    Lose("frames not acknowledged for " + std::to_string(now_ms - unanswered_since_ms_) + " ms");
    return;
  }
  ++pending_attempts_;
  ++counters_.retransmitted;
  pending_sent_ms_ = now_ms;
  try {
    const std::vector<uint8_t> bytes = protocol::EncodeFrame(*pending_);
    link_.Write(bytes.data(), bytes.size());
  } catch (const LinkError& e) {
    Lose(e.what());
  }
}

void DeviceClient::Start(int64_t now_ms) {
  spdlog::info("device: HELLO on {}", link_.Describe());
  Transmit(protocol::MakeHello(0), now_ms);
}

void DeviceClient::Handle(const Frame& frame, int64_t now_ms) {
  switch (static_cast<MessageType>(frame.type)) {
    case MessageType::kHelloReply: {
      const auto reply = protocol::ParseHelloReply(frame);
      if (!reply) return;
      if (reply->protocol_version != protocol::kProtocolVersion) {
        Lose("the device speaks protocol version " + std::to_string(reply->protocol_version) +
             ", this host " + std::to_string(protocol::kProtocolVersion));
        return;
      }
      hello_ = reply;
      unanswered_since_ms_ = now_ms;
      if (pending_ && pending_->type == static_cast<uint8_t>(MessageType::kHello)) pending_.reset();
      spdlog::info(
          "device: protocol {}, max {} mm/s and {} rad/s, travel {}..{} mm, force "
          "sensor {}",
          reply->protocol_version, reply->max_translation_speed_mm_s,
          reply->max_rotation_speed_rad_s, reply->travel_min_mm, reply->travel_max_mm,
          (reply->capabilities & 1) ? "yes" : "no");
      Transmit(protocol::MakeSetWatchdog(0, settings_.device_watchdog_ms), now_ms);
      return;
    }
    case MessageType::kAck: {
      const auto ack = protocol::ParseAck(frame);
      if (!ack) return;
      unanswered_since_ms_ = now_ms;  // an answer, even to a replaced frame: the device lives
      if (!pending_ || ack->seq != pending_->seq) return;
      ++counters_.acked;
      pending_.reset();
      if (ack->seq + 1 == next_seq_ && !ready_ && hello_) {  // the SET_WATCHDOG after HELLO
        ready_ = true;
        spdlog::info("device ready (watchdog {} ms)", settings_.device_watchdog_ms);
        if (deferred_) {
          const DeviceAction action = *deferred_;
          deferred_.reset();
          Command(action, 0, 0, now_ms);
        }
      }
      return;
    }
    case MessageType::kNak: {
      const auto nak = protocol::ParseNak(frame);
      if (!nak) return;
      unanswered_since_ms_ = now_ms;
      if (!pending_ || nak->seq != pending_->seq) return;
      ++counters_.naked;
      if (nak->reason == protocol::NakReason::kCrc) {
        Resend(now_ms);
        return;
      }
      spdlog::warn("device refused {} seq {}: {}", protocol::TypeName(pending_->type), nak->seq,
                   protocol::NakReasonName(nak->reason));
      pending_.reset();
      return;
    }
    case MessageType::kStatus: {
      const auto s = protocol::ParseStatus(frame);
      if (!s) return;
      ++counters_.statuses;
      // STATUS answers a STATUS_REQUEST (the keepalive while nothing else is sent).
      if (pending_ && pending_->type == static_cast<uint8_t>(MessageType::kStatusRequest)) {
        pending_.reset();
        unanswered_since_ms_ = now_ms;
      }
      DeviceReport r;
      r.homed = (s->flags & protocol::status_flag::kHomed) != 0;
      r.homing = s->mode == protocol::DeviceMode::kHoming;
      r.estop_latched = (s->flags & protocol::status_flag::kEstopLatched) != 0;
      r.faults = s->faults;
      r.inserted_mm = s->inserted_mm;
      r.rotation_rad = s->rotation_rad;
      r.translation_speed_mm_s = s->translation_speed_mm_s;
      r.rotation_speed_rad_s = s->rotation_speed_rad_s;
      r.force_valid = (s->flags & protocol::status_flag::kForceValid) != 0;
      r.base_force_n = s->base_force_n;
      report_ = r;
      report_ms_ = now_ms;
      return;
    }
    default:
      return;  // nothing else comes from a device
  }
}

void DeviceClient::Poll(int64_t now_ms, int wait_ms) {
  if (link_lost()) return;
  uint8_t buffer[512];
  try {
    size_t n = link_.Read(buffer, sizeof buffer, wait_ms);
    while (n > 0) {
      decoder_.Feed(buffer, n, now_ms);
      n = link_.Read(buffer, sizeof buffer, 0);
    }
  } catch (const LinkError& e) {
    Lose(e.what());
    return;
  }
  while (auto frame = decoder_.Next(now_ms)) Handle(*frame, now_ms);
  if (pending_ && now_ms - pending_sent_ms_ > settings_.ack_timeout_ms) Resend(now_ms);
}

void DeviceClient::Command(DeviceAction action, double translation_mm_s, double rotation_rad_s,
                           int64_t now_ms) {
  if (link_lost()) return;
  if (!ready_) {
    if (action == DeviceAction::kHome || action == DeviceAction::kEstop ||
        action == DeviceAction::kResetEstop) {
      deferred_ = action;
    }
    return;
  }
  const bool changed = !sent_any_ || action != last_action_ ||
                       (action == DeviceAction::kVelocity &&
                        (translation_mm_s != last_v_ || rotation_rad_s != last_w_));
  // Home, e-stop and its reset are sent once per change; velocity and stop are repeated as the
  // keepalive.
  const bool keepalive = now_ms - last_sent_ms_ >= settings_.keepalive_ms &&
                         (action == DeviceAction::kVelocity || action == DeviceAction::kStop);
  if (!changed && !keepalive) {
    if (now_ms - last_sent_ms_ >= settings_.keepalive_ms) {
      Transmit(protocol::MakeFrame(MessageType::kStatusRequest, 0), now_ms);
      last_sent_ms_ = now_ms;
    }
    return;
  }
  switch (action) {
    case DeviceAction::kVelocity:
      Transmit(protocol::MakeVelocity(
                   0, {static_cast<float>(translation_mm_s), static_cast<float>(rotation_rad_s)}),
               now_ms);
      break;
    case DeviceAction::kStop:
      Transmit(protocol::MakeFrame(MessageType::kStop, 0), now_ms);
      break;
    case DeviceAction::kEstop:
      Transmit(protocol::MakeFrame(MessageType::kEstop, 0), now_ms);
      break;
    case DeviceAction::kHome:
      Transmit(protocol::MakeFrame(MessageType::kHome, 0), now_ms);
      break;
    case DeviceAction::kResetEstop:
      Transmit(protocol::MakeFrame(MessageType::kResetEstop, 0), now_ms);
      break;
  }
  sent_any_ = true;
  last_action_ = action;
  last_v_ = translation_mm_s;
  last_w_ = rotation_rad_s;
  last_sent_ms_ = now_ms;
}

}  // namespace gw::manipulator
