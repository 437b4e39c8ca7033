// The messages of the device protocol (docs/device_protocol.md, sections 4 and 5) and their
// payloads, to and from Frame. Decoding checks the payload's length for its type and returns
// nothing for a frame that does not fit; values are checked where the document says so.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "manipulator_agent/protocol/frame_codec.h"

namespace gw::manipulator::protocol {

inline constexpr uint16_t kProtocolVersion = 1;

enum class MessageType : uint8_t {
  kHello = 0x01,
  kHome = 0x02,
  kVelocity = 0x03,
  kStop = 0x04,
  kEstop = 0x05,
  kResetEstop = 0x06,
  kStatusRequest = 0x07,
  kSetWatchdog = 0x08,
  kAck = 0x80,
  kNak = 0x81,
  kHelloReply = 0x82,
  kStatus = 0x90,
};

enum class NakReason : uint8_t {
  kCrc = 1,
  kType = 2,
  kLength = 3,
  kStaleSeq = 4,
  kState = 5,
  kRange = 6,
};

enum class DeviceMode : uint8_t {
  kIdle = 0,
  kHoming = 1,
  kMoving = 2,
  kWatchdogStop = 3,
  kEstop = 4,
  kFault = 5,
};

// STATUS flags and fault bits.
namespace status_flag {
inline constexpr uint8_t kHomed = 1 << 0;
inline constexpr uint8_t kEstopLatched = 1 << 1;
inline constexpr uint8_t kLimitMin = 1 << 2;
inline constexpr uint8_t kLimitMax = 1 << 3;
inline constexpr uint8_t kForceValid = 1 << 4;
}  // namespace status_flag
namespace fault_bit {
inline constexpr uint16_t kOverCurrent = 1 << 0;
inline constexpr uint16_t kEncoder = 1 << 1;
inline constexpr uint16_t kHardLimit = 1 << 2;
inline constexpr uint16_t kWatchdog = 1 << 3;
inline constexpr uint16_t kSupply = 1 << 4;
inline constexpr uint16_t kOverForce = 1 << 5;
}  // namespace fault_bit

// The payload length of each type; -1 for a type the protocol does not define.
int PayloadBytes(uint8_t type);
std::string TypeName(uint8_t type);
std::string NakReasonName(NakReason reason);

struct VelocityPayload {
  float translation_mm_s = 0;
  float rotation_rad_s = 0;
};

struct AckPayload {
  uint16_t seq = 0;
};

struct NakPayload {
  uint16_t seq = 0;
  NakReason reason = NakReason::kType;
};

struct HelloReplyPayload {
  uint16_t protocol_version = kProtocolVersion;
  uint16_t watchdog_ms = 250;
  float max_translation_speed_mm_s = 0;
  float max_rotation_speed_rad_s = 0;
  float travel_min_mm = 0;
  float travel_max_mm = 0;
  uint8_t capabilities = 0;  // bit 0: base force measured
};

struct StatusPayload {
  uint32_t device_time_ms = 0;
  DeviceMode mode = DeviceMode::kIdle;
  uint8_t flags = 0;
  uint16_t faults = 0;
  float inserted_mm = 0;
  float rotation_rad = 0;
  float translation_speed_mm_s = 0;
  float rotation_speed_rad_s = 0;
  float base_force_n = 0;
  uint16_t last_host_seq = 0;
};

// Frames of each message (seq as given).
Frame MakeFrame(MessageType type, uint16_t seq);  // a message without payload
Frame MakeHello(uint16_t seq);
Frame MakeVelocity(uint16_t seq, const VelocityPayload& velocity);
Frame MakeSetWatchdog(uint16_t seq, uint16_t timeout_ms);
Frame MakeAck(uint16_t device_seq, uint16_t acked_seq);
Frame MakeNak(uint16_t device_seq, uint16_t refused_seq, NakReason reason);
Frame MakeHelloReply(uint16_t device_seq, const HelloReplyPayload& reply);
Frame MakeStatus(uint16_t device_seq, const StatusPayload& status);

// Payloads of frames; empty if the frame is not of that type or its payload does not fit.
std::optional<uint16_t> ParseHello(const Frame& frame);  // the protocol version
std::optional<VelocityPayload> ParseVelocity(const Frame& frame);
std::optional<uint16_t> ParseSetWatchdog(const Frame& frame);
std::optional<AckPayload> ParseAck(const Frame& frame);
std::optional<NakPayload> ParseNak(const Frame& frame);
std::optional<HelloReplyPayload> ParseHelloReply(const Frame& frame);
std::optional<StatusPayload> ParseStatus(const Frame& frame);

// Where a host frame's seq stands against the last one the device executed (section 3).
enum class SeqOrder { kSame, kNewer, kOlder };
SeqOrder CompareSeq(uint16_t seq, uint16_t last_executed);

}  // namespace gw::manipulator::protocol
