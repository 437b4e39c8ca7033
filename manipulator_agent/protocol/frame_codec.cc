#include "manipulator_agent/protocol/frame_codec.h"

#include <stdexcept>
#include <string>

#include "manipulator_agent/protocol/crc16.h"

namespace gw::manipulator::protocol {

std::vector<uint8_t> EncodeFrame(const Frame& frame) {
  if (frame.payload.size() > kMaxPayloadBytes) {
    throw std::invalid_argument("device frame payload of " + std::to_string(frame.payload.size()) +
                                " bytes, above the protocol's " + std::to_string(kMaxPayloadBytes));
  }
  std::vector<uint8_t> bytes;
  bytes.reserve(kHeaderBytes + frame.payload.size() + 2);
  bytes.push_back(kStart0);
  bytes.push_back(kStart1);
  bytes.push_back(static_cast<uint8_t>(frame.payload.size()));
  bytes.push_back(static_cast<uint8_t>(frame.seq & 0xFF));
  bytes.push_back(static_cast<uint8_t>(frame.seq >> 8));
  bytes.push_back(frame.type);
  bytes.insert(bytes.end(), frame.payload.begin(), frame.payload.end());
  const uint16_t crc = Crc16(bytes.data() + 2, bytes.size() - 2);
  bytes.push_back(static_cast<uint8_t>(crc & 0xFF));
  bytes.push_back(static_cast<uint8_t>(crc >> 8));
  return bytes;
}

void FrameDecoder::Feed(const uint8_t* data, size_t size, int64_t now_ms) {
  if (buffer_.empty()) first_byte_ms_ = now_ms;
  buffer_.insert(buffer_.end(), data, data + size);
}

void FrameDecoder::Skip(size_t bytes) {
  for (size_t i = 0; i < bytes && !buffer_.empty(); ++i) buffer_.pop_front();
  counters_.skipped_bytes += bytes;
}

std::optional<Frame> FrameDecoder::TakeAt(size_t start) {
  if (buffer_.size() < start + kHeaderBytes) return std::nullopt;
  if (buffer_[start] != kStart0 || buffer_[start + 1] != kStart1) return std::nullopt;
  const size_t length = buffer_[start + 2];
  if (length > kMaxPayloadBytes) return std::nullopt;
  const size_t total = kHeaderBytes + length + 2;
  if (buffer_.size() < start + total) return std::nullopt;
  uint8_t body[kMaxFrameBytes];
  for (size_t i = 0; i < total; ++i) body[i] = buffer_[start + i];
  const uint16_t crc = static_cast<uint16_t>(body[total - 2] | (body[total - 1] << 8));
  if (Crc16(body + 2, total - 4) != crc) return std::nullopt;
  Frame frame;
  frame.seq = static_cast<uint16_t>(body[3] | (body[4] << 8));
  frame.type = body[5];
  frame.payload.assign(body + kHeaderBytes, body + kHeaderBytes + length);
  Skip(start);
  for (size_t i = 0; i < total; ++i) buffer_.pop_front();
  ++counters_.frames;
  return frame;
}

std::optional<Frame> FrameDecoder::LookAhead(int64_t now_ms) {
  // The frame at the front is incomplete. If it is a false start (garbage that looks like a
  // header with a long length), a real frame may already be complete behind it: take that one
  // now instead of after the timeout. (A real frame containing a complete frame with a good CRC
  // in its payload would be cut: one chance in 65 536 per such payload.)
  for (size_t start = 1; start + kHeaderBytes <= buffer_.size(); ++start) {
    if (buffer_[start] != kStart0) continue;
    if (auto frame = TakeAt(start)) {
      ++counters_.false_starts;
      first_byte_ms_ = now_ms;
      return frame;
    }
  }
  return std::nullopt;
}

std::optional<Frame> FrameDecoder::Next(int64_t now_ms) {
  while (!buffer_.empty()) {
    // Find the start marker.
    if (buffer_[0] != kStart0 || (buffer_.size() >= 2 && buffer_[1] != kStart1)) {
      Skip(1);
      first_byte_ms_ = now_ms;
      continue;
    }
    if (buffer_.size() < kHeaderBytes) {
      if (now_ms - first_byte_ms_ > kFrameTimeoutMs) {
        ++counters_.timeouts;
        Skip(1);
        continue;
      }
      return LookAhead(now_ms);
    }
    const size_t length = buffer_[2];
    if (length > kMaxPayloadBytes) {
      ++counters_.bad_lengths;
      Skip(1);
      continue;
    }
    const size_t total = kHeaderBytes + length + 2;
    if (buffer_.size() < total) {
      if (now_ms - first_byte_ms_ > kFrameTimeoutMs) {
        ++counters_.timeouts;
        Skip(1);
        continue;
      }
      return LookAhead(now_ms);
    }
    if (auto frame = TakeAt(0)) {
      first_byte_ms_ = now_ms;
      return frame;
    }
    ++counters_.crc_errors;
    Skip(1);
  }
  return std::nullopt;
}

}  // namespace gw::manipulator::protocol
