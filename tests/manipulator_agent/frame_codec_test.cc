// The device protocol's frames and messages against docs/device_protocol.md: the CRC's check
// value, the byte layout of the document's example, every message through encode and decode,
// and a decoder that finds every frame in streams of garbage, damaged frames and any chunking.
#include "manipulator_agent/protocol/frame_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "manipulator_agent/protocol/crc16.h"
#include "manipulator_agent/protocol/messages.h"

namespace gw::manipulator::protocol {
namespace {

std::vector<Frame> DecodeAll(const std::vector<uint8_t>& bytes, FrameDecoder* decoder,
                             size_t chunk = 1 << 20, int64_t now_ms = 0) {
  std::vector<Frame> frames;
  for (size_t at = 0; at < bytes.size(); at += chunk) {
    const size_t n = std::min(chunk, bytes.size() - at);
    decoder->Feed(bytes.data() + at, n, now_ms);
    while (auto frame = decoder->Next(now_ms)) frames.push_back(*frame);
  }
  return frames;
}

TEST(Crc16, CheckValueOfTheDocument) {
  const std::string check = "123456789";
  EXPECT_EQ(Crc16(reinterpret_cast<const uint8_t*>(check.data()), check.size()), 0x29B1);
  EXPECT_EQ(Crc16(nullptr, 0), 0xFFFF);
}

TEST(FrameCodec, TheDocumentsHelloExample) {
  const std::vector<uint8_t> bytes = EncodeFrame(MakeHello(0));
  ASSERT_EQ(bytes.size(), 10u);
  const std::vector<uint8_t> head = {0xA5, 0x5A, 0x02, 0x00, 0x00, 0x01, 0x01, 0x00};
  EXPECT_TRUE(std::equal(head.begin(), head.end(), bytes.begin()));
  const uint16_t crc = Crc16(bytes.data() + 2, 6);
  EXPECT_EQ(bytes[8], crc & 0xFF);  // low byte first
  EXPECT_EQ(bytes[9], crc >> 8);
}

TEST(FrameCodec, SeqAndFieldsAreLittleEndian) {
  const std::vector<uint8_t> bytes = EncodeFrame(MakeVelocity(0x1234, {1.5f, -2.0f}));
  EXPECT_EQ(bytes[3], 0x34);
  EXPECT_EQ(bytes[4], 0x12);
  EXPECT_EQ(bytes[5], 0x03);
  // 1.5f = 0x3FC00000
  EXPECT_EQ(bytes[6], 0x00);
  EXPECT_EQ(bytes[8], 0xC0);
  EXPECT_EQ(bytes[9], 0x3F);
}

TEST(Messages, EveryMessageSurvivesEncodingAndDecoding) {
  FrameDecoder decoder;
  StatusPayload status;
  status.device_time_ms = 123456789;
  status.mode = DeviceMode::kWatchdogStop;
  status.flags = status_flag::kHomed | status_flag::kForceValid;
  status.faults = fault_bit::kWatchdog;
  status.inserted_mm = 123.25f;
  status.rotation_rad = -7.5f;
  status.translation_speed_mm_s = 4.0f;
  status.rotation_speed_rad_s = -0.5f;
  status.base_force_n = 0.75f;
  status.last_host_seq = 65535;
  HelloReplyPayload reply;
  reply.watchdog_ms = 300;
  reply.max_translation_speed_mm_s = 20;
  reply.max_rotation_speed_rad_s = 12.5f;
  reply.travel_min_mm = 0;
  reply.travel_max_mm = 310;
  reply.capabilities = 1;
  std::vector<uint8_t> stream;
  for (const Frame& f :
       {MakeHello(1), MakeFrame(MessageType::kHome, 2), MakeVelocity(3, {2.5f, 0.25f}),
        MakeFrame(MessageType::kStop, 4), MakeFrame(MessageType::kEstop, 5),
        MakeFrame(MessageType::kResetEstop, 6), MakeFrame(MessageType::kStatusRequest, 7),
        MakeSetWatchdog(8, 250), MakeAck(9, 3), MakeNak(10, 4, NakReason::kStaleSeq),
        MakeHelloReply(11, reply), MakeStatus(12, status)}) {
    ASSERT_EQ(static_cast<int>(f.payload.size()), PayloadBytes(f.type)) << TypeName(f.type);
    const auto bytes = EncodeFrame(f);
    stream.insert(stream.end(), bytes.begin(), bytes.end());
  }
  const std::vector<Frame> frames = DecodeAll(stream, &decoder, 3);
  ASSERT_EQ(frames.size(), 12u);
  EXPECT_EQ(ParseHello(frames[0]), kProtocolVersion);
  const auto v = ParseVelocity(frames[2]);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->translation_mm_s, 2.5f);
  EXPECT_EQ(v->rotation_rad_s, 0.25f);
  EXPECT_EQ(ParseSetWatchdog(frames[7]), 250);
  EXPECT_EQ(ParseAck(frames[8])->seq, 3);
  EXPECT_EQ(ParseNak(frames[9])->reason, NakReason::kStaleSeq);
  const auto r = ParseHelloReply(frames[10]);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->watchdog_ms, 300);
  EXPECT_EQ(r->travel_max_mm, 310.0f);
  EXPECT_EQ(r->capabilities, 1);
  const auto s = ParseStatus(frames[11]);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->device_time_ms, 123456789u);
  EXPECT_EQ(s->mode, DeviceMode::kWatchdogStop);
  EXPECT_EQ(s->flags, status.flags);
  EXPECT_EQ(s->faults, status.faults);
  EXPECT_EQ(s->inserted_mm, 123.25f);
  EXPECT_EQ(s->base_force_n, 0.75f);
  EXPECT_EQ(s->last_host_seq, 65535);
  for (size_t k = 0; k < frames.size(); ++k) EXPECT_EQ(frames[k].seq, k + 1);
}

TEST(Messages, PayloadsOfTheWrongTypeOrLengthAreRefused) {
  Frame velocity = MakeVelocity(1, {1, 1});
  EXPECT_FALSE(ParseStatus(velocity));
  velocity.payload.pop_back();
  EXPECT_FALSE(ParseVelocity(velocity));
  StatusPayload status;
  Frame bad_mode = MakeStatus(1, status);
  bad_mode.payload[4] = 9;  // no such mode
  EXPECT_FALSE(ParseStatus(bad_mode));
  EXPECT_EQ(PayloadBytes(0x42), -1);
  EXPECT_EQ(TypeName(0x42), "type 0x42");
  Frame big;
  big.payload.assign(kMaxPayloadBytes + 1, 0);
  EXPECT_THROW(EncodeFrame(big), std::invalid_argument);
}

TEST(FrameDecoder, DamagedFramesAreCountedAndTheNextIsFound) {
  const auto good1 = EncodeFrame(MakeVelocity(1, {1, 2}));
  auto damaged = EncodeFrame(MakeVelocity(2, {3, 4}));
  damaged[7] ^= 0x10;  // a flipped bit in the payload
  const auto good2 = EncodeFrame(MakeVelocity(3, {5, 6}));
  std::vector<uint8_t> stream = {0x00, 0xA5, 0x13, 0xA5, 0x5A, 0xFF};  // noise, a false start
  stream.insert(stream.end(), good1.begin(), good1.end());
  stream.insert(stream.end(), damaged.begin(), damaged.end());
  stream.insert(stream.end(), good2.begin(), good2.end());
  FrameDecoder decoder;
  const std::vector<Frame> frames = DecodeAll(stream, &decoder, 1);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].seq, 1);
  EXPECT_EQ(frames[1].seq, 3);
  EXPECT_EQ(decoder.counters().crc_errors, 1u);
  EXPECT_EQ(decoder.counters().bad_lengths, 1u);  // A5 5A FF: length 255
  EXPECT_GT(decoder.counters().skipped_bytes, 0u);
}

TEST(FrameDecoder, AStartMarkerInsideAPayloadDoesNotLoseTheFrame) {
  // 0xA5 0x5A as the bytes of a float inside the payload.
  Frame f = MakeFrame(MessageType::kSetWatchdog, 7);
  f.payload = {0xA5, 0x5A};
  const auto bytes = EncodeFrame(f);
  const std::vector<uint8_t> stream = {0xA5, 0x5A, 0x05};  // a false header first
  std::vector<uint8_t> all(stream);
  all.insert(all.end(), bytes.begin(), bytes.end());
  FrameDecoder decoder;
  const auto frames = DecodeAll(all, &decoder, 1);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 7);
}

TEST(FrameDecoder, AnIncompleteFrameTimesOut) {
  const auto bytes = EncodeFrame(MakeVelocity(9, {1, 1}));
  FrameDecoder decoder;
  decoder.Feed(bytes.data(), 5, 0);  // the rest never comes
  EXPECT_FALSE(decoder.Next(5));
  EXPECT_FALSE(decoder.Next(kFrameTimeoutMs + 1));
  EXPECT_EQ(decoder.counters().timeouts, 1u);
  EXPECT_EQ(decoder.buffered_bytes(), 0u);
  const auto next = EncodeFrame(MakeVelocity(10, {1, 1}));
  decoder.Feed(next.data(), next.size(), 30);
  const auto frame = decoder.Next(30);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->seq, 10);
}

TEST(FrameDecoder, RandomStreamsOfFramesAndGarbage) {
  std::mt19937 rng(20261217);
  int lost = 0, spurious = 0, total = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> stream;
    std::vector<uint16_t> sent;
    const int count = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k < count; ++k) {
      const int garbage = static_cast<int>(rng() % 12);
      for (int g = 0; g < garbage; ++g) {
        // Garbage rich in start-marker bytes.
        const uint32_t r = rng();
        stream.push_back(r % 3 == 0 ? 0xA5 : (r % 3 == 1 ? 0x5A : static_cast<uint8_t>(r >> 8)));
      }
      const uint16_t seq = static_cast<uint16_t>(rng());
      const auto bytes = EncodeFrame(
          MakeVelocity(seq, {static_cast<float>(rng() % 100), static_cast<float>(rng() % 7)}));
      stream.insert(stream.end(), bytes.begin(), bytes.end());
      sent.push_back(seq);
    }
    FrameDecoder decoder;
    const auto frames = DecodeAll(stream, &decoder, 1 + rng() % 9);
    // Every frame sent comes out, in order; a garbage byte sequence can pass the CRC only by
    // chance (1 in 65 536 per attempt), and then it may swallow the frame after it.
    size_t next = 0;
    for (const Frame& f : frames) {
      if (next < sent.size() && f.seq == sent[next] && f.type == 0x03) {
        ++next;
      } else {
        ++spurious;
      }
    }
    lost += static_cast<int>(sent.size() - next);
    total += static_cast<int>(sent.size());
  }
  EXPECT_GT(total, 8000);
  EXPECT_LE(lost, 2);
  EXPECT_LE(spurious, 2);
}

TEST(FrameDecoder, RandomBytesNeverYieldAnInvalidFrame) {
  std::mt19937 rng(7);
  FrameDecoder decoder;
  std::vector<uint8_t> chunk(257);
  for (int trial = 0; trial < 3000; ++trial) {
    for (auto& b : chunk) b = static_cast<uint8_t>(rng());
    decoder.Feed(chunk.data(), 1 + rng() % chunk.size(), trial);
    while (auto frame = decoder.Next(trial)) EXPECT_LE(frame->payload.size(), kMaxPayloadBytes);
  }
  EXPECT_LT(decoder.buffered_bytes(), kMaxFrameBytes + 257);
}

TEST(Sequence, NewerOlderAndTheWrapAround) {
  EXPECT_EQ(CompareSeq(5, 5), SeqOrder::kSame);
  EXPECT_EQ(CompareSeq(6, 5), SeqOrder::kNewer);
  EXPECT_EQ(CompareSeq(4, 5), SeqOrder::kOlder);
  EXPECT_EQ(CompareSeq(0, 65535), SeqOrder::kNewer);  // wrapped
  EXPECT_EQ(CompareSeq(65535, 0), SeqOrder::kOlder);
  EXPECT_EQ(CompareSeq(5 + 32767, 5), SeqOrder::kNewer);
  EXPECT_EQ(CompareSeq(static_cast<uint16_t>(5 + 32768), 5), SeqOrder::kOlder);
}

}  // namespace
}  // namespace gw::manipulator::protocol
