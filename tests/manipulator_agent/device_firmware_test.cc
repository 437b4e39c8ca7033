// The device side of the protocol (device/device_firmware.h) and the host's client against it
// (backend/device_client.h): sequence numbers (a retransmission answered but not executed twice,
// an older seq refused), the device watchdog, refusals before homing and of absurd values, and
// a device that answers garbage or nothing, which the client must call a lost link.
#include "manipulator_agent/device/device_firmware.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>

#include "manipulator_agent/backend/device_client.h"
#include "manipulator_agent/backend/simulated_link.h"

namespace gw::manipulator {
namespace {

using protocol::Frame;
using protocol::MessageType;
using protocol::NakReason;

// A host talking to the firmware directly, on a clock of its own.
class Bench {
 public:
  Bench()
      : firmware_(std::make_unique<RampMotionModel>(RampMotionSettings{}), FirmwareSettings{}, 0) {}

  std::vector<Frame> Send(const Frame& frame) {
    const auto bytes = protocol::EncodeFrame(frame);
    firmware_.Receive(bytes.data(), bytes.size(), now_ms_);
    return Replies();
  }
  std::vector<Frame> Replies() {
    const auto out = firmware_.TakeOutput();
    decoder_.Feed(out.data(), out.size(), now_ms_);
    std::vector<Frame> frames;
    while (auto f = decoder_.Next(now_ms_)) {
      if (f->type != static_cast<uint8_t>(MessageType::kStatus)) frames.push_back(*f);
    }
    return frames;
  }
  void Advance(int64_t ms) {
    for (int64_t k = 0; k < ms; ++k) {
      ++now_ms_;
      firmware_.Tick(now_ms_);
    }
    Replies();
  }
  void Home() {
    Send(protocol::MakeHello(seq_++));
    Send(protocol::MakeFrame(MessageType::kHome, seq_++));
    Advance(2000);
    ASSERT_EQ(firmware_.mode(), protocol::DeviceMode::kIdle);
  }
  uint16_t NextSeq() { return seq_++; }
  DeviceFirmware& firmware() { return firmware_; }

 private:
  DeviceFirmware firmware_;
  protocol::FrameDecoder decoder_;
  int64_t now_ms_ = 0;
  uint16_t seq_ = 0;
};

bool IsNak(const std::vector<Frame>& replies, NakReason reason) {
  return replies.size() == 1 && protocol::ParseNak(replies[0]) &&
         protocol::ParseNak(replies[0])->reason == reason;
}

TEST(DeviceFirmware, NoVelocityBeforeHoming) {
  Bench bench;
  bench.Send(protocol::MakeHello(bench.NextSeq()));
  EXPECT_TRUE(
      IsNak(bench.Send(protocol::MakeVelocity(bench.NextSeq(), {5, 0})), NakReason::kState));
  bench.Advance(200);
  EXPECT_EQ(bench.firmware().motion().translation_speed_mm_s, 0);
}

TEST(DeviceFirmware, ARetransmissionIsAnsweredButNotExecutedTwiceAndOlderSeqsAreRefused) {
  Bench bench;
  bench.Home();
  const uint16_t seq = bench.NextSeq();
  const auto first = bench.Send(protocol::MakeVelocity(seq, {5, 0}));
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(protocol::ParseAck(first[0])->seq, seq);
  const uint64_t executed = bench.firmware().counters().executed;
  const auto again = bench.Send(protocol::MakeVelocity(seq, {9, 0}));  // same seq, other value
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(protocol::ParseAck(again[0])->seq, seq);
  EXPECT_EQ(bench.firmware().counters().executed, executed);
  EXPECT_EQ(bench.firmware().last_velocity().translation_mm_s, 5.0f);
  EXPECT_TRUE(IsNak(bench.Send(protocol::MakeVelocity(static_cast<uint16_t>(seq - 1), {9, 0})),
                    NakReason::kStaleSeq));
  EXPECT_EQ(bench.firmware().last_velocity().translation_mm_s, 5.0f);
}

TEST(DeviceFirmware, AStopIsASetPointOfZero) {
  // The twin logs every set-point the device follows (the loop's latency is read from it): a
  // STOP is one, of 0, and the last velocity frame stays what it was.
  Bench bench;
  bench.Home();
  bench.Send(protocol::MakeVelocity(bench.NextSeq(), {5, 1}));
  EXPECT_EQ(bench.firmware().last_set_point().translation_mm_s, 5.0f);
  EXPECT_EQ(bench.firmware().last_set_point().rotation_rad_s, 1.0f);
  const uint64_t stops = bench.firmware().counters().stops;
  bench.Send(protocol::MakeFrame(MessageType::kStop, bench.NextSeq()));
  EXPECT_EQ(bench.firmware().counters().stops, stops + 1);
  EXPECT_EQ(bench.firmware().last_set_point().translation_mm_s, 0.0f);
  EXPECT_EQ(bench.firmware().last_set_point().rotation_rad_s, 0.0f);
  EXPECT_EQ(bench.firmware().last_velocity().translation_mm_s, 5.0f);
}

TEST(DeviceFirmware, AbsurdValuesAndUnknownFramesAreRefusedAndStop) {
  Bench bench;
  bench.Home();
  bench.Send(protocol::MakeVelocity(bench.NextSeq(), {5, 0}));
  bench.Advance(200);
  ASSERT_NEAR(bench.firmware().motion().translation_speed_mm_s, 5, 1e-6);
  EXPECT_TRUE(IsNak(bench.Send(protocol::MakeVelocity(
                        bench.NextSeq(), {std::numeric_limits<float>::quiet_NaN(), 0})),
                    NakReason::kRange));
  EXPECT_TRUE(
      IsNak(bench.Send(protocol::MakeVelocity(bench.NextSeq(), {500, 0})), NakReason::kRange));
  bench.Advance(300);
  EXPECT_EQ(bench.firmware().motion().translation_speed_mm_s, 0);
  Frame unknown;
  unknown.seq = bench.NextSeq();
  unknown.type = 0x42;
  EXPECT_TRUE(IsNak(bench.Send(unknown), NakReason::kType));
  Frame wrong_length = protocol::MakeVelocity(bench.NextSeq(), {1, 1});
  wrong_length.payload.pop_back();
  EXPECT_TRUE(IsNak(bench.Send(wrong_length), NakReason::kLength));
  EXPECT_TRUE(IsNak(bench.Send(protocol::MakeSetWatchdog(bench.NextSeq(), 5)), NakReason::kRange));
}

TEST(DeviceFirmware, TheDeviceWatchdogStopsAQuietHostsMotion) {
  Bench bench;
  bench.Home();
  bench.Send(protocol::MakeVelocity(bench.NextSeq(), {10, 2}));
  bench.Advance(240);
  EXPECT_EQ(bench.firmware().mode(), protocol::DeviceMode::kMoving);
  bench.Advance(20);  // 260 ms without a frame: past the 250 ms watchdog
  EXPECT_EQ(bench.firmware().mode(), protocol::DeviceMode::kWatchdogStop);
  bench.Advance(300);
  EXPECT_EQ(bench.firmware().motion().translation_speed_mm_s, 0);
  EXPECT_EQ(bench.firmware().motion().rotation_speed_rad_s, 0);
  bench.Send(protocol::MakeVelocity(bench.NextSeq(), {3, 0}));
  EXPECT_EQ(bench.firmware().mode(), protocol::DeviceMode::kMoving);
}

TEST(DeviceFirmware, EstopBrakesAtOnceAndResetsOnlyStanding) {
  Bench bench;
  bench.Home();
  bench.Send(protocol::MakeVelocity(bench.NextSeq(), {20, 0}));
  bench.Advance(220);  // at 20 mm/s, before the device watchdog
  ASSERT_NEAR(bench.firmware().motion().translation_speed_mm_s, 20, 1e-6);
  bench.Send(protocol::MakeFrame(MessageType::kEstop, bench.NextSeq()));
  EXPECT_TRUE(IsNak(bench.Send(protocol::MakeFrame(MessageType::kResetEstop, bench.NextSeq())),
                    NakReason::kState));  // still braking
  bench.Advance(15);                      // 20 mm/s at 20 x 100 mm/s^2 stops within 10 ms
  EXPECT_EQ(bench.firmware().motion().translation_speed_mm_s, 0);
  EXPECT_TRUE(
      IsNak(bench.Send(protocol::MakeVelocity(bench.NextSeq(), {5, 0})), NakReason::kState));
  const auto reset = bench.Send(protocol::MakeFrame(MessageType::kResetEstop, bench.NextSeq()));
  ASSERT_EQ(reset.size(), 1u);
  EXPECT_TRUE(protocol::ParseAck(reset[0]));
  EXPECT_FALSE(bench.firmware().estop_latched());
}

TEST(RampMotionModel, BacklashLetsTheWireLagWhenTheCarriageReverses) {
  RampMotionSettings settings;
  settings.backlash_mm = 0.6;
  RampMotionModel model(settings);
  model.SetTarget(5, 0);
  for (int k = 0; k < 1000; ++k) model.Step(0.001);  // 1 s forward
  const MotionState forward = model.State();
  // Pushing: the wire trails the carriage by half the slack.
  EXPECT_NEAR(forward.inserted_mm - forward.wire_inserted_mm, 0.3, 1e-9);
  model.SetTarget(-5, 0);
  for (int k = 0; k < 300; ++k) model.Step(0.001);  // reversing: the slack is taken up first
  const MotionState back = model.State();
  EXPECT_LT(back.inserted_mm, forward.inserted_mm - 0.6);
  EXPECT_NEAR(back.wire_inserted_mm - back.inserted_mm, 0.3, 1e-9);
  EXPECT_NEAR(forward.wire_inserted_mm - back.wire_inserted_mm,
              (forward.inserted_mm - back.inserted_mm) - 0.6, 1e-9);
}

TEST(RampMotionModel, AccelerationLimitsAndTheHardLimitSwitch) {
  RampMotionSettings settings;
  RampMotionModel model(settings);
  model.SetTarget(20, 0);
  model.Step(0.01);
  EXPECT_NEAR(model.State().translation_speed_mm_s, 1.0, 1e-9);  // 100 mm/s^2 for 10 ms
  for (int k = 0; k < 20000; ++k) model.Step(0.001);  // 20 s at 20 mm/s: far past the end
  EXPECT_TRUE(model.State().at_max_switch);
  EXPECT_EQ(model.State().translation_speed_mm_s, 0);
  EXPECT_LE(model.State().inserted_mm, settings.travel_max_mm);
}

int64_t ElapsedMs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                               start)
      .count();
}

// The host's client against the in-process device, answering normally, with garbage, or not.
TEST(DeviceClient, HandshakesAndLosesTheLinkToADeviceThatGoesWrong) {
  for (int variant = 0; variant < 3; ++variant) {
    SimulatedLink link(RampMotionSettings{}, FirmwareSettings{});
    DeviceClient client(link, DeviceClientSettings{});
    const auto start = std::chrono::steady_clock::now();
    client.Start(0);
    while (!client.ready() && ElapsedMs(start) < 2000) client.Poll(ElapsedMs(start), 5);
    ASSERT_TRUE(client.ready()) << "variant " << variant;
    ASSERT_TRUE(client.hello());
    if (variant == 1) link.firmware().AnswerGarbage(true);
    if (variant == 2) link.firmware().Silence(true);
    // An e-stop, then nothing new to say: the client keeps the link alive with STATUS_REQUEST.
    client.Command(DeviceAction::kEstop, 0, 0, ElapsedMs(start));
    while (ElapsedMs(start) < 1500 && !client.link_lost()) {
      client.Command(DeviceAction::kEstop, 0, 0, ElapsedMs(start));
      client.Poll(ElapsedMs(start), 5);
    }
    if (variant == 0) {
      EXPECT_FALSE(client.link_lost()) << client.lost_reason();
      EXPECT_GT(client.counters().statuses, 10u);
      EXPECT_TRUE(client.report());
    } else {
      EXPECT_TRUE(client.link_lost()) << "variant " << variant;
      EXPECT_NE(client.lost_reason().find("not acknowledged"), std::string::npos)
          << client.lost_reason();
      EXPECT_LT(ElapsedMs(start), 1500);
    }
  }
}

}  // namespace
}  // namespace gw::manipulator
