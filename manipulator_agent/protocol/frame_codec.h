// Frames of the device protocol (docs/device_protocol.md, section 2): encoding, and a streaming
// decoder that finds frames in whatever bytes a serial line delivers.
//
//   A5 5A | length u8 | seq u16 | type u8 | payload (length bytes) | crc u16 (over length..payload)
//
// The decoder takes bytes in any chunking, yields each frame with a good CRC once, and
// resynchronises after garbage, a bad length or a bad CRC by searching again from the byte
// after the start marker it tried; a frame that stays incomplete for kFrameTimeoutMs is dropped
// the same way, and a complete good frame already waiting behind an incomplete one (a false
// start in garbage) is taken at once. What it dropped is counted, so a link's health can be
// reported.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace gw::manipulator::protocol {

inline constexpr uint8_t kStart0 = 0xA5;
inline constexpr uint8_t kStart1 = 0x5A;
inline constexpr size_t kMaxPayloadBytes = 64;
inline constexpr size_t kHeaderBytes = 6;  // start marker, length, seq, type
inline constexpr size_t kMaxFrameBytes = kHeaderBytes + kMaxPayloadBytes + 2;
inline constexpr int64_t kFrameTimeoutMs = 20;

struct Frame {
  uint16_t seq = 0;
  uint8_t type = 0;
  std::vector<uint8_t> payload;  // kMaxPayloadBytes at most
};

// The frame's bytes. Throws std::invalid_argument for a payload above kMaxPayloadBytes.
std::vector<uint8_t> EncodeFrame(const Frame& frame);

struct DecoderCounters {
  uint64_t frames = 0;         // good frames yielded
  uint64_t crc_errors = 0;     // complete frames whose CRC did not match
  uint64_t bad_lengths = 0;    // headers with length > kMaxPayloadBytes
  uint64_t timeouts = 0;       // frames that stayed incomplete too long
  uint64_t skipped_bytes = 0;  // bytes outside any good frame
  uint64_t false_starts = 0;   // incomplete "frames" a good frame behind them showed false
};

class FrameDecoder {
 public:
  // Appends received bytes; now_ms: a monotonic clock, for the incomplete-frame timeout.
  void Feed(const uint8_t* data, size_t size, int64_t now_ms);
  // The next good frame, if one is complete.
  std::optional<Frame> Next(int64_t now_ms);
  const DecoderCounters& counters() const { return counters_; }
  size_t buffered_bytes() const { return buffer_.size(); }

 private:
  // Drops the first `bytes` bytes (a start marker that led nowhere, garbage) and counts them.
  void Skip(size_t bytes);
  // The frame starting at buffer_[start] if it is complete with a good CRC (the bytes before
  // it are skipped).
  std::optional<Frame> TakeAt(size_t start);
  std::optional<Frame> LookAhead(int64_t now_ms);

  std::deque<uint8_t> buffer_;
  int64_t first_byte_ms_ = 0;  // when buffer_.front() arrived (approximately: its chunk)
  DecoderCounters counters_;
};

}  // namespace gw::manipulator::protocol
