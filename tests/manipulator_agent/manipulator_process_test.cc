// gw-manipulator with the serial backend, end to end: gw-device-emu on a pseudo-terminal as the
// device, commands and tracking over loopback DDS, ManipulatorState back. Homing before motion,
// motion, the watchdog stop within its bound, the e-stop and its reset, an operator taking over
// and giving back, and a device that disappears (its terminal closed) ending in FAULT.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"
#include "tests/support/edited_config.h"
#include "tests/support/test_participant.h"

namespace {

namespace t = gw::testing;
namespace tb = gw::tb::v2;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string WaitForPath(const std::string& file) {
  const auto deadline = Clock::now() + 10s;
  while (Clock::now() < deadline) {
    std::ifstream in(file);
    std::string path;
    if (in >> path) return path;
    std::this_thread::sleep_for(20ms);
  }
  return "";
}

class ManipulatorProcess : public ::testing::Test {
 protected:
  ManipulatorProcess()
      : participant_(t::TestParticipantOptions("manipulator_process_test")),
        policy_(participant_.MakeWriter<tb::ManipulatorCommand>()),
        operator_(
            participant_.MakeWriter<tb::ManipulatorCommand>("manipulator_command_safety_writer")),
        tracking_(participant_.MakeWriter<tb::TrackingPoints>()),
        states_(participant_.MakeReader<tb::ManipulatorState>()) {}

  // The emulator on a pseudo-terminal and gw-manipulator on it; or, with `simulated`, only
  // gw-manipulator with its in-process device. With `linked`, the manipulator's port is a
  // symbolic link the emulator keeps at port() (a stable name, as /dev/ttyUSB0).
  void StartBoth(const std::vector<std::string>& emulator_flags = {}, bool simulated = false,
                 bool linked = false) {
    dir_ = t::MakeTempDir("manipulator_process");
    std::vector<std::string> manipulator = {t::Executable("gw-manipulator"), "--domain",
                                            std::to_string(t::TestDomain())};
    if (simulated) {
      manipulator.insert(manipulator.end(), {"--backend", "simulated"});
    } else {
      std::vector<std::string> emu = {t::Executable("gw-device-emu"), "--path-file", dir_ + "/pty",
                                      "--seconds", "90"};
      emu.insert(emu.end(), emulator_flags.begin(), emulator_flags.end());
      if (linked) emu.insert(emu.end(), {"--link", port()});
      emulator_ = std::make_unique<t::ChildProcess>(emu, dir_ + "/emu.log");
      const std::string pty = WaitForPath(dir_ + "/pty");
      ASSERT_FALSE(pty.empty()) << emulator_->Output();
      manipulator.insert(manipulator.end(), {"--serial-device", linked ? port() : pty});
    }
    if (!config_edit_.first.empty()) {
      t::WriteDefaultConfigWith("manipulator_agent", config_edit_.first, config_edit_.second,
                                dir_ + "/manipulator_agent.pbtxt");
      manipulator.insert(manipulator.end(), {"--config", dir_ + "/manipulator_agent.pbtxt"});
    }
    manipulator_ = std::make_unique<t::ChildProcess>(manipulator, dir_ + "/manipulator.log");
    // The previous test's processes may still count as matched (until their lease ends): wait
    // for a state from this one, then give its reader the moment to match our writers.
    ASSERT_TRUE(states_.WaitForMatchedWriters(1, 20s)) << manipulator_->Output();
    ASSERT_GE(Until(20.0, [](const tb::ManipulatorState&) { return true; }), 0)
        << manipulator_->Output();
    ASSERT_TRUE(policy_.WaitForMatchedReaders(1, 20s));
    ASSERT_TRUE(operator_.WaitForMatchedReaders(1, 20s));
    std::this_thread::sleep_for(300ms);
  }

  std::string port() const { return dir_ + "/port"; }

  void Send(gw::dds::Writer<tb::ManipulatorCommand>& writer, uint64_t* seq, tb::CommandMode mode,
            const std::string& source, float v = 0, float w = 0) {
    tb::ManipulatorCommand c;
    c.seq(++*seq);
    c.mode(mode);
    c.source(source);
    c.translation_mm_s(v);
    c.rotation_rad_s(w);
    writer.Write(c);
    last_command_sent_ = Clock::now();
  }
  void Track() {
    if (!send_tracking_) return;
    tb::TrackingPoints p;
    p.tip_valid(tip_valid_);
    tracking_.Write(p);
  }
  // The newest state after waiting `for_s` while sending `each` every 50 ms.
  tb::ManipulatorState Watch(double for_s, const std::function<void()>& each = {}) {
    tb::ManipulatorState last;
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(for_s));
    while (Clock::now() < end) {
      if (each) each();
      Track();
      const auto until = Clock::now() + 50ms;
      while (Clock::now() < until) {
        if (auto s = states_.WaitTakeNext(10ms)) last = *s;
      }
    }
    return last;
  }
  // Waits until `done(state)` or the timeout; the seconds it took, or -1.
  double Until(double timeout_s, const std::function<bool(const tb::ManipulatorState&)>& done) {
    const auto start = Clock::now();
    while (std::chrono::duration<double>(Clock::now() - start).count() < timeout_s) {
      if (auto s = states_.WaitTakeNext(5ms); s && done(*s)) {
        return std::chrono::duration<double>(Clock::now() - start).count();
      }
    }
    return -1;
  }

  // Homing before motion, motion, the watchdog stop within its bound.
  void HomeMoveAndStop();
  // Homes, waits for the device's failure to become a FAULT, and checks that velocity commands
  // then move nothing; returns the last state.
  tb::ManipulatorState HomeThenFault() {
    Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
    EXPECT_TRUE(Watch(2.0).homed());
    EXPECT_GE(
        Until(8.0,
              [](const tb::ManipulatorState& st) { return st.mode() == tb::MANIPULATOR_FAULT; }),
        0)
        << manipulator_->Output();
    const tb::ManipulatorState s =
        Watch(0.3, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5); });
    EXPECT_EQ(s.mode(), tb::MANIPULATOR_FAULT);
    return s;
  }

  gw::dds::Participant participant_;
  gw::dds::Writer<tb::ManipulatorCommand> policy_, operator_;
  gw::dds::Writer<tb::TrackingPoints> tracking_;
  gw::dds::Reader<tb::ManipulatorState> states_;
  bool send_tracking_ = true, tip_valid_ = true;
  std::pair<std::string, std::string> config_edit_;  // a line of the default config, replaced
  std::string dir_;
  std::unique_ptr<t::ChildProcess> emulator_, manipulator_;
  uint64_t policy_seq_ = 0, operator_seq_ = 0;
  Clock::time_point last_command_sent_;
};

TEST_F(ManipulatorProcess, HomesMovesAndStopsOnItsWatchdog) {
  StartBoth();
  HomeMoveAndStop();
}

TEST_F(ManipulatorProcess, TheSimulatedBackendBehavesTheSame) {
  StartBoth({}, true);
  HomeMoveAndStop();
}

void ManipulatorProcess::HomeMoveAndStop() {
  // Motion is refused before homing.
  tb::ManipulatorState s =
      Watch(0.5, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5); });
  EXPECT_FALSE(s.homed()) << manipulator_->Output();
  EXPECT_EQ(s.translation_speed_mm_s(), 0);
  Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
  s = Watch(2.0);
  ASSERT_TRUE(s.homed()) << manipulator_->Output();
  EXPECT_NEAR(s.inserted_mm(), -2, 0.01);  // at the switch, 2 mm outside the soft limit
  s = Watch(1.0, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5, 1); });
  EXPECT_EQ(s.mode(), tb::MANIPULATOR_MOVING) << s.reason();
  EXPECT_NEAR(s.translation_speed_mm_s(), 5, 0.01);
  EXPECT_GT(s.inserted_mm(), 2);  // from -2 mm, 1 s at 5 mm/s after a 0.1 s ramp
  EXPECT_EQ(s.last_command_seq(), policy_seq_);
  // The commands stop: counted from the last one (Watch sent it up to 50 ms before it
  // returned), the device stands after the watchdog (0.2 s), not before, and within it plus
  // the deceleration (5 mm/s at 50 mm/s^2: 0.1 s), a state period and the device's status
  // period.
  const double waited_s = Until(2.0, [](const tb::ManipulatorState& st) {
    return st.translation_speed_mm_s() == 0 && st.rotation_speed_rad_s() == 0;
  });
  ASSERT_GT(waited_s, 0.0) << manipulator_->Output();
  const double stopped_s = std::chrono::duration<double>(Clock::now() - last_command_sent_).count();
  EXPECT_GT(stopped_s, 0.2);
  EXPECT_LT(stopped_s, 0.2 + 0.1 + 0.05);
  s = Watch(0.2);
  EXPECT_EQ(s.mode(), tb::MANIPULATOR_WATCHDOG_STOP);
  manipulator_->Signal(SIGTERM);
  EXPECT_EQ(manipulator_->WaitExit(20s), 0) << manipulator_->Output();
}

TEST_F(ManipulatorProcess, EstopLatchesAndAnOperatorTakesOverAndGivesBack) {
  StartBoth();
  Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
  ASSERT_TRUE(Watch(2.0).homed());
  auto drive = [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 4); };
  Watch(0.5, drive);
  Send(policy_, &policy_seq_, tb::COMMAND_ESTOP, "policy");
  const double estopped = Until(1.0, [](const tb::ManipulatorState& st) {
    return st.estop_latched() && st.translation_speed_mm_s() == 0;
  });
  EXPECT_GE(estopped, 0) << manipulator_->Output();
  tb::ManipulatorState s = Watch(0.5, drive);
  EXPECT_EQ(s.mode(), tb::MANIPULATOR_ESTOP);
  EXPECT_EQ(s.translation_speed_mm_s(), 0);
  // Only an operator clears it; then the operator has control and the policy is ignored.
  Send(policy_, &policy_seq_, tb::COMMAND_RESET_ESTOP, "policy");
  EXPECT_TRUE(Watch(0.3).estop_latched());
  Send(operator_, &operator_seq_, tb::COMMAND_RESET_ESTOP, "teleop");
  s = Watch(0.3);
  EXPECT_FALSE(s.estop_latched()) << manipulator_->Output();
  EXPECT_TRUE(s.operator_in_control());
  s = Watch(0.5, drive);
  EXPECT_EQ(s.translation_speed_mm_s(), 0);
  s = Watch(0.5, [&] { Send(operator_, &operator_seq_, tb::COMMAND_VELOCITY, "teleop", 2); });
  EXPECT_NEAR(s.translation_speed_mm_s(), 2, 0.01) << s.reason() << "\n" << manipulator_->Output();
  Send(operator_, &operator_seq_, tb::COMMAND_RELEASE, "teleop");
  s = Watch(0.3);
  EXPECT_FALSE(s.operator_in_control());
}

TEST_F(ManipulatorProcess, LostTrackingStopsThePolicyAndTravelEndsAtItsLimit) {
  StartBoth();
  Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
  ASSERT_TRUE(Watch(2.0).homed());
  auto drive = [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5); };
  ASSERT_NEAR(Watch(0.5, drive).translation_speed_mm_s(), 5, 0.01);
  tip_valid_ = false;  // the tracker reports the tip lost
  tb::ManipulatorState s = Watch(0.5, drive);
  EXPECT_EQ(s.translation_speed_mm_s(), 0);
  EXPECT_EQ(s.reason(), "tracking lost");
  tip_valid_ = true;
  ASSERT_NEAR(Watch(0.5, drive).translation_speed_mm_s(), 5, 0.01);
  send_tracking_ = false;  // the tracker goes quiet: after its 0.267 s deadline, lost as well
  s = Watch(0.6, drive);
  EXPECT_EQ(s.translation_speed_mm_s(), 0);
  EXPECT_EQ(s.reason(), "tracking lost");
  send_tracking_ = true;
  // Retracting towards the soft limit at 0 mm ends there, clear of the switch at -2 mm.
  s = Watch(2.0, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", -10); });
  EXPECT_EQ(s.translation_speed_mm_s(), 0);
  EXPECT_GE(s.inserted_mm(), -0.01);
  EXPECT_LT(s.inserted_mm(), 0.5);
  EXPECT_EQ(s.mode(), tb::MANIPULATOR_IDLE) << s.reason() << s.fault();
}

// gw-manipulator stalls (SIGSTOP: as a host under load, or a debugger, would) while it drives the
// wire towards the soft limit at 0 mm, 2 mm from it: nearer than full speed could stop in once
// the device's own watchdog (0.25 s) has run. The travel rule commanded a speed the device's
// watchdog stop still ends short of the limit from.
TEST_F(ManipulatorProcess, AHostStalledNearTheTravelLimitStopsShortOfIt) {
  StartBoth();
  Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
  ASSERT_TRUE(Watch(2.0).homed());
  ASSERT_GT(Watch(1.5, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 10); })
                .inserted_mm(),
            8.0);
  // Retract at full speed until the wire is within 2 mm of the limit.
  bool near_limit = false;
  float speed_mm_s = 0;
  for (const auto end = Clock::now() + 5s; Clock::now() < end && !near_limit;) {
    Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", -10);
    Track();
    for (const auto until = Clock::now() + 20ms; Clock::now() < until && !near_limit;) {
      if (auto s = states_.WaitTakeNext(2ms); s && s->inserted_mm() < 2.0) {
        near_limit = true;
        speed_mm_s = s->translation_speed_mm_s();
      }
    }
  }
  ASSERT_TRUE(near_limit) << manipulator_->Output();
  manipulator_->Signal(SIGSTOP);
  std::this_thread::sleep_for(800ms);  // the device's watchdog, its braking, standing still
  manipulator_->Signal(SIGCONT);
  EXPECT_LT(speed_mm_s, -2.0) << "it was still moving when the host stalled";
  // Its own watchdog has expired meanwhile: the agent stops at once; the device stood already.
  float min_inserted_mm = 1e9;
  for (const auto end = Clock::now() + 500ms; Clock::now() < end;) {
    if (auto s = states_.WaitTakeNext(10ms))
      min_inserted_mm = std::min(min_inserted_mm, s->inserted_mm());
  }
  EXPECT_GE(min_inserted_mm, -0.01) << manipulator_->Output();
  EXPECT_LT(min_inserted_mm, 2.0);
  EXPECT_EQ(Watch(0.2).mode(), tb::MANIPULATOR_WATCHDOG_STOP);
}

// The commanding process dies (SIGKILL, no goodbye): the watchdog stops the wire within its
// bound, counted from the kill (its last command was at most 50 ms earlier).
TEST_F(ManipulatorProcess, AKilledPolicyProcessEndsInAStop) {
  StartBoth();
  t::ChildProcess policy({t::Executable("gw-wire-peer"), "drive", "--domain",
                          std::to_string(t::TestDomain()), "--mm-s", "5", "--seconds", "60"},
                         dir_ + "/policy.log");
  ASSERT_TRUE(policy.WaitForOutput("driving", 30s)) << policy.Output();
  ASSERT_GE(Until(3.0,
                  [](const tb::ManipulatorState& st) {
                    return std::abs(st.translation_speed_mm_s() - 5) < 0.01;
                  }),
            0)
      << manipulator_->Output();
  policy.Signal(SIGKILL);
  const double stopped = Until(2.0, [](const tb::ManipulatorState& st) {
    return st.translation_speed_mm_s() == 0 && st.rotation_speed_rad_s() == 0;
  });
  EXPECT_GT(stopped, 0.0) << manipulator_->Output();
  EXPECT_LT(stopped, 0.2 + 0.1 + 0.05);  // watchdog + deceleration from 5 mm/s + reporting
  EXPECT_EQ(Watch(0.1).mode(), tb::MANIPULATOR_WATCHDOG_STOP);
}

// An operator's first command takes control within one control period (133 ms).
TEST_F(ManipulatorProcess, TheOperatorTakesOverWithinOneControlPeriod) {
  StartBoth();
  Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
  ASSERT_TRUE(Watch(2.0).homed());
  Watch(0.5, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5); });
  Send(operator_, &operator_seq_, tb::COMMAND_VELOCITY, "teleop", 1);
  const double taken =
      Until(1.0, [](const tb::ManipulatorState& st) { return st.operator_in_control(); });
  EXPECT_GE(taken, 0.0);
  EXPECT_LT(taken, 1.0 / 7.5);
}

TEST_F(ManipulatorProcess, SigusrOneIsALocalEstop) {
  StartBoth();
  Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
  ASSERT_TRUE(Watch(2.0).homed());
  Watch(0.5, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5); });
  manipulator_->Signal(SIGUSR1);
  const double latched = Until(1.0, [](const tb::ManipulatorState& st) {
    return st.estop_latched() && st.translation_speed_mm_s() == 0;
  });
  EXPECT_GE(latched, 0.0) << manipulator_->Output();
  EXPECT_LT(latched, 0.1);
  EXPECT_NE(manipulator_->Output().find("local e-stop (SIGUSR1)"), std::string::npos);
}

TEST_F(ManipulatorProcess, ADeviceThatAnswersGarbageIsAFault) {
  StartBoth({"--garbage-after-s", "5"});
  const tb::ManipulatorState s = HomeThenFault();
  EXPECT_EQ(s.translation_speed_mm_s(), 0);
  // No answer decodes any more: whichever notices first, the link timeout (no STATUS for
  // 0.1 s) or the client (no ACK for 80 ms), the fault is the link's.
  EXPECT_TRUE(s.fault().find("no device status") != std::string::npos ||
              s.fault().find("device link lost") != std::string::npos)
      << s.fault();
}

// The port disappears (the emulator closes its terminal): FAULT. A device on the same port name
// again (a replugged cable: the emulator restarted behind the same link) is found again by
// itself, but the fault holds, and the policy cannot re-arm it: only an operator's HOME does,
// and the policy moves the wire only after the operator gives control back.
TEST_F(ManipulatorProcess, ADeviceThatDisappearsIsAFaultUntilReArmed) {
  StartBoth({"--close-after-s", "6"}, false, true);
  const tb::ManipulatorState s = HomeThenFault();
  EXPECT_NE(s.fault().find("link lost"), std::string::npos) << s.fault();
  EXPECT_NE(s.reason().find("waiting for the device"), std::string::npos) << s.reason();
  EXPECT_EQ(emulator_->WaitExit(10s), 0);
  // Long enough without a port for the agent's attempts to reopen it to fail (every 0.5 s).
  const tb::ManipulatorState gone = Watch(1.2);
  EXPECT_EQ(gone.mode(), tb::MANIPULATOR_FAULT) << manipulator_->Output();

  t::ChildProcess replugged({t::Executable("gw-device-emu"), "--link", port(), "--seconds", "60"},
                            dir_ + "/emu2.log");
  ASSERT_GE(Until(5.0,
                  [](const tb::ManipulatorState& st) {
                    return st.reason().find("COMMAND_HOME re-arms") != std::string::npos;
                  }),
            0)
      << manipulator_->Output();
  // Back, but still FAULT: the policy's commands move nothing and its HOME re-arms nothing.
  Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
  tb::ManipulatorState back =
      Watch(1.0, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5); });
  EXPECT_EQ(back.mode(), tb::MANIPULATOR_FAULT) << back.reason();
  EXPECT_EQ(back.translation_speed_mm_s(), 0);
  EXPECT_FALSE(back.homed());  // a restarted device has lost its home
  // The operator re-arms: homing, then the operator's own jog moves the wire.
  Send(operator_, &operator_seq_, tb::COMMAND_HOME, "teleop");
  EXPECT_GE(Until(5.0, [](const tb::ManipulatorState& st) { return st.homed(); }), 0)
      << manipulator_->Output();
  back = Watch(0.5, [&] { Send(operator_, &operator_seq_, tb::COMMAND_VELOCITY, "teleop", 3); });
  EXPECT_EQ(back.mode(), tb::MANIPULATOR_MOVING) << back.reason() << "\n" << manipulator_->Output();
  EXPECT_NEAR(back.translation_speed_mm_s(), 3, 0.01);
  EXPECT_TRUE(back.fault().empty()) << back.fault();
  back = Watch(0.3, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5); });
  EXPECT_NE(back.translation_speed_mm_s(), 5);  // the operator holds control
  // Given back: the policy's samples reach the agent again once the operator's writer, the
  // owner, has missed its deadline (267 ms), and then ramp up.
  Send(operator_, &operator_seq_, tb::COMMAND_RELEASE, "teleop");
  const double policy_again = Until(3.0, [&](const tb::ManipulatorState& st) {
    Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5);
    Track();
    return std::abs(st.translation_speed_mm_s() - 5) < 0.01;
  });
  EXPECT_GE(policy_again, 0) << manipulator_->Output();
  replugged.Signal(SIGTERM);
  EXPECT_EQ(replugged.WaitExit(10s), 0);
  manipulator_->Signal(SIGTERM);
  EXPECT_EQ(manipulator_->WaitExit(20s), 0) << manipulator_->Output();
}

// The device measures the force at the wire's base: the wire meets an obstacle 10 mm past the
// switch and the force grows 0.1 N/mm; above the limit (0.5 N, at about 15 mm) the agent latches
// a FAULT and the wire stops, however the policy goes on commanding.
TEST_F(ManipulatorProcess, ABaseForceAboveTheLimitIsAFault) {
  config_edit_ = {"max_base_force_n: 0 ", "max_base_force_n: 0.5 "};
  StartBoth({"--force-sensor", "--obstacle-at-mm", "10"});
  Send(policy_, &policy_seq_, tb::COMMAND_HOME, "policy");
  ASSERT_TRUE(Watch(2.0).homed()) << manipulator_->Output();
  tb::ManipulatorState moving;
  const double faulted = Until(8.0, [&](const tb::ManipulatorState& st) {
    Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5);
    Track();
    if (st.mode() != tb::MANIPULATOR_FAULT) moving = st;
    return st.mode() == tb::MANIPULATOR_FAULT;
  });
  ASSERT_GE(faulted, 0) << manipulator_->Output();
  // Not before the force reached the limit, 5 mm past the obstacle (the encoder's zero is where
  // the obstacle's distance counts from), and within a state period (0.1 mm) of it.
  EXPECT_GT(moving.inserted_mm(), 14.6);
  EXPECT_LT(moving.inserted_mm(), 15.05);
  const tb::ManipulatorState s =
      Watch(0.5, [&] { Send(policy_, &policy_seq_, tb::COMMAND_VELOCITY, "policy", 5); });
  EXPECT_EQ(s.mode(), tb::MANIPULATOR_FAULT);
  EXPECT_NE(s.fault().find("base force"), std::string::npos) << s.fault();
  EXPECT_EQ(s.translation_speed_mm_s(), 0);
}

}  // namespace
