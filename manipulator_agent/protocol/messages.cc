#include "manipulator_agent/protocol/messages.h"

#include <cstring>

namespace gw::manipulator::protocol {

namespace {

// Little-endian writing and reading of the payload fields.
class Writer {
 public:
  explicit Writer(std::vector<uint8_t>* out) : out_(out) {}
  void U8(uint8_t v) { out_->push_back(v); }
  void U16(uint16_t v) {
    out_->push_back(static_cast<uint8_t>(v & 0xFF));
    out_->push_back(static_cast<uint8_t>(v >> 8));
  }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out_->push_back(static_cast<uint8_t>((v >> (8 * i)) & 0xFF));
  }
  void F32(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    U32(bits);
  }

 private:
  std::vector<uint8_t>* out_;
};

class Reader {
 public:
  explicit Reader(const std::vector<uint8_t>& in) : in_(in) {}
  uint8_t U8() { return in_[at_++]; }
  uint16_t U16() {
    const uint16_t v = static_cast<uint16_t>(in_[at_] | (in_[at_ + 1] << 8));
    at_ += 2;
    return v;
  }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
      v |= static_cast<uint32_t>(in_[at_ + static_cast<size_t>(i)]) << (8 * i);
    at_ += 4;
    return v;
  }
  float F32() {
    const uint32_t bits = U32();
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

 private:
  const std::vector<uint8_t>& in_;
  size_t at_ = 0;
};

bool Fits(const Frame& frame, MessageType type) {
  return frame.type == static_cast<uint8_t>(type) &&
         static_cast<int>(frame.payload.size()) == PayloadBytes(frame.type);
}

Frame Start(MessageType type, uint16_t seq) {
  Frame frame;
  frame.seq = seq;
  frame.type = static_cast<uint8_t>(type);
  return frame;
}

}  // namespace

int PayloadBytes(uint8_t type) {
  switch (static_cast<MessageType>(type)) {
    case MessageType::kHello:
      return 2;
    case MessageType::kHome:
    case MessageType::kStop:
    case MessageType::kEstop:
    case MessageType::kResetEstop:
    case MessageType::kStatusRequest:
      return 0;
    case MessageType::kVelocity:
      return 8;
    case MessageType::kSetWatchdog:
      return 2;
    case MessageType::kAck:
      return 2;
    case MessageType::kNak:
      return 3;
    case MessageType::kHelloReply:
      return 21;
    case MessageType::kStatus:
      return 30;
  }
  return -1;
}

std::string TypeName(uint8_t type) {
  switch (static_cast<MessageType>(type)) {
    case MessageType::kHello:
      return "HELLO";
    case MessageType::kHome:
      return "HOME";
    case MessageType::kVelocity:
      return "VELOCITY";
    case MessageType::kStop:
      return "STOP";
    case MessageType::kEstop:
      return "ESTOP";
    case MessageType::kResetEstop:
      return "RESET_ESTOP";
    case MessageType::kStatusRequest:
      return "STATUS_REQUEST";
    case MessageType::kSetWatchdog:
      return "SET_WATCHDOG";
    case MessageType::kAck:
      return "ACK";
    case MessageType::kNak:
      return "NAK";
    case MessageType::kHelloReply:
      return "HELLO_REPLY";
    case MessageType::kStatus:
      return "STATUS";
  }
  return "type 0x" + std::string(1, "0123456789ABCDEF"[type >> 4]) +
         std::string(1, "0123456789ABCDEF"[type & 0xF]);
}

std::string NakReasonName(NakReason reason) {
  switch (reason) {
    case NakReason::kCrc:
      return "CRC";
    case NakReason::kType:
      return "TYPE";
    case NakReason::kLength:
      return "LENGTH";
    case NakReason::kStaleSeq:
      return "STALE_SEQ";
    case NakReason::kState:
      return "STATE";
    case NakReason::kRange:
      return "RANGE";
  }
  return "reason " + std::to_string(static_cast<int>(reason));
}

Frame MakeFrame(MessageType type, uint16_t seq) { return Start(type, seq); }

Frame MakeHello(uint16_t seq) {
  Frame f = Start(MessageType::kHello, seq);
  Writer(&f.payload).U16(kProtocolVersion);
  return f;
}

Frame MakeVelocity(uint16_t seq, const VelocityPayload& velocity) {
  Frame f = Start(MessageType::kVelocity, seq);
  Writer w(&f.payload);
  w.F32(velocity.translation_mm_s);
  w.F32(velocity.rotation_rad_s);
  return f;
}

Frame MakeSetWatchdog(uint16_t seq, uint16_t timeout_ms) {
  Frame f = Start(MessageType::kSetWatchdog, seq);
  Writer(&f.payload).U16(timeout_ms);
  return f;
}

Frame MakeAck(uint16_t device_seq, uint16_t acked_seq) {
  Frame f = Start(MessageType::kAck, device_seq);
  Writer(&f.payload).U16(acked_seq);
  return f;
}

Frame MakeNak(uint16_t device_seq, uint16_t refused_seq, NakReason reason) {
  Frame f = Start(MessageType::kNak, device_seq);
  Writer w(&f.payload);
  w.U16(refused_seq);
  w.U8(static_cast<uint8_t>(reason));
  return f;
}

Frame MakeHelloReply(uint16_t device_seq, const HelloReplyPayload& r) {
  Frame f = Start(MessageType::kHelloReply, device_seq);
  Writer w(&f.payload);
  w.U16(r.protocol_version);
  w.U16(r.watchdog_ms);
  w.F32(r.max_translation_speed_mm_s);
  w.F32(r.max_rotation_speed_rad_s);
  w.F32(r.travel_min_mm);
  w.F32(r.travel_max_mm);
  w.U8(r.capabilities);
  return f;
}

Frame MakeStatus(uint16_t device_seq, const StatusPayload& s) {
  Frame f = Start(MessageType::kStatus, device_seq);
  Writer w(&f.payload);
  w.U32(s.device_time_ms);
  w.U8(static_cast<uint8_t>(s.mode));
  w.U8(s.flags);
  w.U16(s.faults);
  w.F32(s.inserted_mm);
  w.F32(s.rotation_rad);
  w.F32(s.translation_speed_mm_s);
  w.F32(s.rotation_speed_rad_s);
  w.F32(s.base_force_n);
  w.U16(s.last_host_seq);
  return f;
}

std::optional<uint16_t> ParseHello(const Frame& frame) {
  if (!Fits(frame, MessageType::kHello)) return std::nullopt;
  return Reader(frame.payload).U16();
}

std::optional<VelocityPayload> ParseVelocity(const Frame& frame) {
  if (!Fits(frame, MessageType::kVelocity)) return std::nullopt;
  Reader r(frame.payload);
  VelocityPayload v;
  v.translation_mm_s = r.F32();
  v.rotation_rad_s = r.F32();
  return v;
}

std::optional<uint16_t> ParseSetWatchdog(const Frame& frame) {
  if (!Fits(frame, MessageType::kSetWatchdog)) return std::nullopt;
  return Reader(frame.payload).U16();
}

std::optional<AckPayload> ParseAck(const Frame& frame) {
  if (!Fits(frame, MessageType::kAck)) return std::nullopt;
  return AckPayload{Reader(frame.payload).U16()};
}

std::optional<NakPayload> ParseNak(const Frame& frame) {
  if (!Fits(frame, MessageType::kNak)) return std::nullopt;
  Reader r(frame.payload);
  NakPayload n;
  n.seq = r.U16();
  n.reason = static_cast<NakReason>(r.U8());
  return n;
}

std::optional<HelloReplyPayload> ParseHelloReply(const Frame& frame) {
  if (!Fits(frame, MessageType::kHelloReply)) return std::nullopt;
  Reader r(frame.payload);
  HelloReplyPayload h;
  h.protocol_version = r.U16();
  h.watchdog_ms = r.U16();
  h.max_translation_speed_mm_s = r.F32();
  h.max_rotation_speed_rad_s = r.F32();
  h.travel_min_mm = r.F32();
  h.travel_max_mm = r.F32();
  h.capabilities = r.U8();
  return h;
}

std::optional<StatusPayload> ParseStatus(const Frame& frame) {
  if (!Fits(frame, MessageType::kStatus)) return std::nullopt;
  Reader r(frame.payload);
  StatusPayload s;
  s.device_time_ms = r.U32();
  const uint8_t mode = r.U8();
  if (mode > static_cast<uint8_t>(DeviceMode::kFault)) return std::nullopt;
  s.mode = static_cast<DeviceMode>(mode);
  s.flags = r.U8();
  s.faults = r.U16();
  s.inserted_mm = r.F32();
  s.rotation_rad = r.F32();
  s.translation_speed_mm_s = r.F32();
  s.rotation_speed_rad_s = r.F32();
  s.base_force_n = r.F32();
  s.last_host_seq = r.U16();
  return s;
}

SeqOrder CompareSeq(uint16_t seq, uint16_t last_executed) {
  const uint16_t d = static_cast<uint16_t>(seq - last_executed);
  if (d == 0) return SeqOrder::kSame;
  return d < 0x8000 ? SeqOrder::kNewer : SeqOrder::kOlder;
}

}  // namespace gw::manipulator::protocol
