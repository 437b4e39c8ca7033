// The digital twin in the loop, every process the user runs: gw-twin (the simulated phantom
// behind the device protocol on a pseudo-terminal, its fluoroscopy on the domain), gw-tracker
// on those frames, gw-manipulator on the twin's port. This test commands as a policy would and
// sees only what a testbench sees: the tracked tip moves up the vein while the wire is pushed,
// the wire stops when the commands stop, and a twin that dies (SIGKILL) is a FAULT. The twin's
// ground truth in its run directory agrees.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"
#include "tests/support/test_participant.h"

namespace {

namespace t = gw::testing;
namespace tb = gw::tb::v2;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class TwinLoop : public ::testing::Test {
 protected:
  TwinLoop()
      : participant_(t::TestParticipantOptions("twin_loop_test")),
        commands_(participant_.MakeWriter<tb::ManipulatorCommand>()),
        states_(participant_.MakeReader<tb::ManipulatorState>()),
        points_(participant_.MakeReader<tb::TrackingPoints>()) {}

  void Send(tb::CommandMode mode, float v = 0) {
    tb::ManipulatorCommand c;
    c.seq(++seq_);
    c.mode(mode);
    c.source("policy");
    c.translation_mm_s(v);
    commands_.Write(c);
  }
  // Takes what came for `seconds`, sending `each` every 50 ms.
  void Watch(double seconds, const std::function<void()>& each = {}) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(seconds));
    while (Clock::now() < end) {
      if (each) each();
      const auto until = Clock::now() + 50ms;
      while (Clock::now() < until) {
        if (auto s = states_.WaitTakeNext(5ms)) state_ = *s;
        while (auto p = points_.TakeNext()) {
          if (p->tip_valid() && p->points_image_mm().size() >= 2) {
            tip_z_mm_ = p->points_image_mm()[1];
            ++valid_points_;
          }
        }
      }
    }
  }

  gw::dds::Participant participant_;
  gw::dds::Writer<tb::ManipulatorCommand> commands_;
  gw::dds::Reader<tb::ManipulatorState> states_;
  gw::dds::Reader<tb::TrackingPoints> points_;
  tb::ManipulatorState state_;
  double tip_z_mm_ = -1e9;
  int valid_points_ = 0;
  uint64_t seq_ = 0;
};

TEST_F(TwinLoop, TheTrackedTipFollowsTheCommandsAndEveryFailureStopsTheWire) {
  const std::string dir = t::MakeTempDir("twin_loop");
  const std::string domain = std::to_string(t::TestDomain());
  t::ChildProcess twin({t::Executable("gw-twin"), "--domain", domain, "--link", dir + "/port",
                        "--run-dir", dir, "--seconds", "120"},
                       dir + "/twin.log");
  ASSERT_TRUE(twin.WaitForOutput("FluoroFrame", 20s)) << twin.Output();
  t::ChildProcess tracker({t::Executable("gw-tracker"), "run", "--domain", domain},
                          dir + "/tracker.log");
  t::ChildProcess manipulator(
      {t::Executable("gw-manipulator"), "--domain", domain, "--serial-device", dir + "/port"},
      dir + "/manipulator.log");
  ASSERT_TRUE(states_.WaitForMatchedWriters(1, 20s)) << manipulator.Output();
  ASSERT_TRUE(commands_.WaitForMatchedReaders(1, 20s));
  ASSERT_TRUE(points_.WaitForMatchedWriters(1, 20s)) << tracker.Output();
  // The tracker's first valid tip: its reader matched the twin's writer and a frame was tracked.
  for (int k = 0; k < 100 && valid_points_ == 0; ++k) Watch(0.1);
  ASSERT_GT(valid_points_, 0) << tracker.Output() << twin.Output();

  Send(tb::COMMAND_HOME);
  for (int k = 0; k < 60 && !state_.homed(); ++k) Watch(0.1);
  ASSERT_TRUE(state_.homed()) << manipulator.Output();
  Watch(1.0);  // the wire settles at its home insertion
  const double start_inserted_mm = state_.inserted_mm(), start_tip_z_mm = tip_z_mm_;

  // Pushed at 5 mm/s for 4 s: the tracker, on the twin's frames alone, sees the tip go up.
  Watch(4.0, [&] { Send(tb::COMMAND_VELOCITY, 5); });
  EXPECT_EQ(state_.mode(), tb::MANIPULATOR_MOVING) << state_.reason();
  EXPECT_GT(state_.inserted_mm() - start_inserted_mm, 15.0) << manipulator.Output();
  EXPECT_GT(tip_z_mm_ - start_tip_z_mm, 10.0) << tracker.Output();

  // The commands stop: the watchdog stops the wire, and the tracked tip stands.
  Watch(1.0);
  EXPECT_EQ(state_.mode(), tb::MANIPULATOR_WATCHDOG_STOP)
      << state_.reason() << manipulator.Output();
  EXPECT_EQ(state_.translation_speed_mm_s(), 0);
  // The carriage stands; the tracked tip moves far less than the 5 mm a second of pushing gives
  // (a pushed wire relaxes forward a little once its base stops, and the tracker has its noise).
  const double stopped_tip_z_mm = tip_z_mm_, stopped_inserted_mm = state_.inserted_mm();
  Watch(1.0);
  EXPECT_NEAR(state_.inserted_mm(), stopped_inserted_mm, 0.01);
  EXPECT_NEAR(tip_z_mm_, stopped_tip_z_mm, 2.5) << tracker.Output();

  // The twin dies mid-push: no device, a FAULT, no motion.
  Watch(0.5, [&] { Send(tb::COMMAND_VELOCITY, 5); });
  twin.Signal(SIGKILL);
  ASSERT_TRUE(twin.WaitExit(10s));
  Watch(1.0, [&] { Send(tb::COMMAND_VELOCITY, 5); });
  EXPECT_EQ(state_.mode(), tb::MANIPULATOR_FAULT) << state_.reason() << manipulator.Output();
  EXPECT_NE(state_.fault().find("link"), std::string::npos) << state_.fault();

  // The twin's own record: the wire went in, by the amount the agent reported.
  std::ifstream truth(dir + "/twin_truth.csv");
  std::string header, row, last;
  std::getline(truth, header);
  EXPECT_EQ(header.rfind("frame_seq,stamp_s,wire_step,inserted_mm", 0), 0u) << header;
  int rows = 0;
  while (std::getline(truth, row)) {
    ++rows;
    if (!row.empty()) last = row;
  }
  EXPECT_GT(rows, 50);
  std::stringstream fields(last);
  std::string field;
  for (int k = 0; k < 4; ++k) std::getline(fields, field, ',');
  EXPECT_GT(std::stod(field), 25.0 + 15.0) << last;

  manipulator.Signal(SIGTERM);
  tracker.Signal(SIGTERM);
  EXPECT_EQ(manipulator.WaitExit(20s), 0) << manipulator.Output();
  EXPECT_EQ(tracker.WaitExit(20s), 0) << tracker.Output();
}

}  // namespace
