// The testbench in the loop, every process a user runs: gw-twin (the phantom behind the device
// protocol), gw-tracker, gw-manipulator and gw-testbench, with a small policy that pushes the
// wire straight in (an exported ONNX file: the --policy FILE path of a trained run).
//
//  - deploy/testbench.sh up runs episodes to a targets file and ends cleanly by itself: the
//    report (Table 1 rows, episodes with the twin's truth beside the bench's verdict, every
//    step), a readable video per episode, nothing left running.
//  - Safety in the loop: an operator takes over mid-episode and gives back; an e-stop latches
//    against the policy; SIGKILL of the testbench, of the tracker and of the twin each stop the
//    wire: the stop is commanded within two control periods and the carriage stands after the
//    device's own braking.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <thread>

#include "actor_worker/task/evaluation_report.h"
#include "actor_worker/testbench/bench_targets.h"
#include "idl/dds/participant.h"
#include "sim_core/anatomy/vessel_file.h"
#include "tests/support/child_process.h"
#include "tests/support/edited_config.h"
#include "tests/support/push_policy.h"
#include "tests/support/test_participant.h"

namespace {

namespace t = gw::testing;
namespace tb = gw::tb::v2;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr double kPeriodS = 1.0 / 7.5;
using t::WritePushPolicy;

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

size_t Column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return k;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

using t::ReadFile;

TEST(TestbenchProcess, TheScriptRunsEpisodesOnTheTwinAndLeavesAReportAndVideos) {
  const std::string dir = t::MakeTempDir("testbench_up");
  const std::string policy = WritePushPolicy(dir);
  // Short episodes (20 steps, 2.7 s): the loop is what is tested, not the policy.
  t::WriteDefaultConfigWith("actor_worker", "max_episode_steps: 300", "max_episode_steps: 20",
                            dir + "/actor.pbtxt");
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel("porcine_liver_v2");
  gw::actor::WriteTargetsCsv(gw::actor::DrawEvaluationTargets(vessel, 1, 5), vessel,
                             dir + "/targets.csv");
  const std::string run = dir + "/run";
  const std::string script = t::SourceDir() + "/deploy/testbench.sh";
  t::ChildProcess up({"/bin/bash", script, "up", "--twin", "ideal", "--policy", policy, "--targets",
                      dir + "/targets.csv", "--actor-config", dir + "/actor.pbtxt", "--domain",
                      std::to_string(t::TestDomain()), "--run-dir", run},
                     dir + "/up.log");
  const std::optional<int> rc = up.WaitExit(150s);
  ASSERT_TRUE(rc.has_value()) << up.Output();
  ASSERT_EQ(*rc, 0) << up.Output() << ReadFile(run + "/logs/testbench.log");

  // Table 1: one row per hepatic vein and "all", three episodes in all.
  const auto evaluation = ReadCsv(run + "/eval/evaluation.csv");
  ASSERT_EQ(evaluation.size(), 5u);
  EXPECT_EQ(evaluation[4][Column(evaluation[0], "main_branch")], "all");
  EXPECT_EQ(evaluation[4][Column(evaluation[0], "episodes")], "3");
  EXPECT_EQ(evaluation[4][Column(evaluation[0], "policy_version")], "7");
  // Episodes: finished by the bench, judged by it and by the twin's truth. An attempt the bench
  // ended (bench_error: a tracking loss on a loaded machine) is a row of its own and the target
  // is tried again, so there are three judged rows and perhaps some of those.
  const auto episodes = ReadCsv(run + "/eval/episodes.csv");
  ASSERT_GE(episodes.size(), 4u);
  int judged = 0;
  size_t judged_step_rows = 0, retried_step_rows = 0;  // with each episode's final frame
  for (size_t e = 1; e < episodes.size(); ++e) {
    const std::string outcome = episodes[e][Column(episodes[0], "outcome")];
    const size_t step_rows = std::stoul(episodes[e][Column(episodes[0], "steps")]) + 1;
    if (outcome == "bench_error") {
      EXPECT_NE(episodes[e][Column(episodes[0], "bench_error")], "");
      retried_step_rows += step_rows;
      continue;
    }
    ++judged;
    judged_step_rows += step_rows;
    EXPECT_TRUE(outcome == "success" || outcome == "wrong_branch" || outcome == "entanglement" ||
                outcome == "timeout")
        << outcome;
    EXPECT_NE(episodes[e][Column(episodes[0], "true_outcome")], "");
    // The tracker's 3-D tip against the simulator's: back-projected within a few mm.
    EXPECT_LT(std::stod(episodes[e][Column(episodes[0], "tracker_tip_error_mm")]), 6.0);
  }
  EXPECT_EQ(judged, 3);
  // Every step of every judged episode and its final frame, with the push commanded (and the
  // steps an ended attempt got to).
  const auto steps = ReadCsv(run + "/eval/steps.csv");
  EXPECT_GE(steps.size(), 1 + judged_step_rows);
  EXPECT_LE(steps.size(), 1 + judged_step_rows + retried_step_rows);
  EXPECT_NEAR(std::stod(steps[1][Column(steps[0], "translation_mm_s")]), 8.0, 1e-3);
  EXPECT_TRUE(fs::exists(run + "/eval/trajectories.png"));
  EXPECT_NE(ReadFile(run + "/eval/report.txt").find("the bench's verdict is the truth's in"),
            std::string::npos);
  // A video per episode, readable, a frame per step plus the verdict held for a second. A step
  // whose image the testbench did not get (FluoroFrame is best effort: a loaded machine drops
  // one now and then) is left out and counted: every step is either in a video or counted.
  // (An ended attempt has a video too, of the steps it got to, so the totals are compared only
  // when every attempt was judged.)
  int video_frames = 0, step_frames = 0;
  for (size_t e = 0; e + 1 < episodes.size(); ++e) {
    if (episodes[e + 1][Column(episodes[0], "outcome")] == "bench_error") continue;
    char name[64];
    std::snprintf(name, sizeof name, "/videos/episode_%03zu.avi", e);
    cv::VideoCapture video(run + name);
    ASSERT_TRUE(video.isOpened()) << name;
    const int steps = std::stoi(episodes[e + 1][Column(episodes[0], "steps")]);
    const int frames = static_cast<int>(video.get(cv::CAP_PROP_FRAME_COUNT));
    EXPECT_LE(frames, steps + 1 + 7) << name;
    EXPECT_GE(frames, (steps + 1) / 2 + 7) << name << ": most of its frames are missing";
    video_frames += frames - 7;
    step_frames += steps + 1;
  }
  const std::string log = ReadFile(run + "/logs/testbench.log");
  int written = -1, left_out = -1;
  const size_t at = log.find(" video frames, ");
  ASSERT_NE(at, std::string::npos) << log;
  const size_t open = log.rfind('(', at);
  ASSERT_EQ(std::sscanf(log.c_str() + log.find(", ", open) + 2, "%d video frames, %d left out",
                        &written, &left_out),
            2)
      << log;
  if (retried_step_rows == 0) {
    EXPECT_EQ(written, video_frames);
    EXPECT_EQ(written + left_out, step_frames);
  }
  // The twin's record, the logs, and nothing left running or recorded.
  EXPECT_TRUE(fs::exists(run + "/twin/twin_truth.csv"));
  for (const char* log : {"twin", "tracker", "manipulator", "testbench"})
    EXPECT_TRUE(fs::exists(run + "/logs/" + log + ".log")) << log;
  EXPECT_TRUE(fs::is_empty(run + "/testbench")) << "pid files left behind";
  t::ChildProcess status({"/bin/bash", script, "status", "--run-dir", run}, dir + "/status.log");
  ASSERT_EQ(status.WaitExit(20s), 0);
  EXPECT_EQ(status.Output().find(": running"), std::string::npos) << status.Output();
}

// A signal to the whole process group of `testbench.sh up` (a terminal, timeout, a service
// manager) stops it in order, and the testbench still writes its report: its processes are not
// in that group, so the script's own SIGTERM is the only one they get (a second signal would
// make the testbench stop at once, its report unwritten).
TEST(TestbenchProcess, AGroupSignalStopsTheBenchInOrderAndKeepsTheReport) {
  const std::string dir = t::MakeTempDir("testbench_group");
  const std::string policy = WritePushPolicy(dir);
  const std::string run = dir + "/run";
  const std::string script = t::SourceDir() + "/deploy/testbench.sh";
  // setsid: the script leads a process group of its own, which the test then signals.
  t::ChildProcess up({"/usr/bin/setsid", "/bin/bash", script, "up", "--twin", "ideal", "--policy",
                      policy, "--targets-per-branch", "5", "--videos", "none", "--domain",
                      std::to_string(t::TestDomain()), "--run-dir", run},
                     dir + "/up.log");
  const auto start = Clock::now();
  while (ReadFile(run + "/logs/testbench.log").find("] episode 0 (") == std::string::npos) {
    ASSERT_LT(Clock::now() - start, 120s) << up.Output() << ReadFile(run + "/logs/testbench.log");
    std::this_thread::sleep_for(200ms);
  }
  ASSERT_EQ(::kill(-up.pid(), SIGTERM), 0);
  ASSERT_TRUE(up.WaitExit(60s).has_value()) << up.Output();
  const auto episodes = ReadCsv(run + "/eval/episodes.csv");
  EXPECT_GE(episodes.size(), 2u) << ReadFile(run + "/logs/testbench.log");
  EXPECT_TRUE(fs::exists(run + "/eval/report.txt")) << ReadFile(run + "/logs/testbench.log");
  EXPECT_TRUE(fs::is_empty(run + "/testbench")) << "pid files left behind";
}

// The bench's processes started one by one, so each can be killed; the test watches the
// manipulator's state as an operator's console would, and commands as an operator.
class TestbenchSafety : public ::testing::Test {
 protected:
  TestbenchSafety()
      : participant_(t::TestParticipantOptions("testbench_safety")),
        operator_(
            participant_.MakeWriter<tb::ManipulatorCommand>("manipulator_command_safety_writer")),
        states_(participant_.MakeReader<tb::ManipulatorState>()),
        dir_(t::MakeTempDir("testbench_safety")),
        domain_(std::to_string(t::TestDomain())),
        policy_(WritePushPolicy(dir_)) {}

  void StartTwin() {
    twin_ = std::make_unique<t::ChildProcess>(
        std::vector<std::string>{t::Executable("gw-twin"), "--domain", domain_, "--link",
                                 dir_ + "/port", "--run-dir", dir_ + "/twin", "--seconds", "300"},
        dir_ + "/twin.log");
    ASSERT_TRUE(twin_->WaitForOutput("FluoroFrame", 20s)) << twin_->Output();
  }
  void StartTracker() {
    tracker_ = std::make_unique<t::ChildProcess>(
        std::vector<std::string>{t::Executable("gw-tracker"), "run", "--domain", domain_},
        dir_ + "/tracker.log");
  }
  void StartTestbench() {
    testbench_ = std::make_unique<t::ChildProcess>(
        std::vector<std::string>{t::Executable("gw-testbench"), "--domain", domain_, "--policy",
                                 policy_, "--targets-per-branch", "20", "--videos", "none",
                                 "--run-dir", dir_ + "/run", "--wait-s", "30"},
        dir_ + "/testbench.log");
  }
  void Operator(tb::CommandMode mode) {
    tb::ManipulatorCommand c;
    c.seq(++operator_seq_);
    c.mode(mode);
    c.source("teleop");
    operator_.Write(c);
  }
  // Takes states for `seconds`; `each` runs every 50 ms.
  void Watch(double seconds, const std::function<void()>& each = {}) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(seconds));
    while (Clock::now() < end) {
      if (each) each();
      const auto until = Clock::now() + 50ms;
      while (Clock::now() < until)
        if (auto s = states_.WaitTakeNext(5ms)) state_ = *s;
    }
  }
  // Seconds until `done(state)` holds, or -1 after `limit_s`.
  double Until(double limit_s, const std::function<bool(const tb::ManipulatorState&)>& done) {
    const auto start = Clock::now();
    while (Clock::now() - start < std::chrono::duration<double>(limit_s)) {
      if (auto s = states_.WaitTakeNext(2ms)) {
        state_ = *s;
        if (done(state_)) return std::chrono::duration<double>(Clock::now() - start).count();
      }
    }
    return -1;
  }
  bool WaitPushing(double limit_s) {
    return Until(limit_s, [](const tb::ManipulatorState& s) {
             return s.mode() == tb::MANIPULATOR_MOVING && s.translation_speed_mm_s() > 7.0;
           }) >= 0;
  }
  static bool Standing(const tb::ManipulatorState& s) {
    return s.translation_speed_mm_s() == 0 && s.rotation_speed_rad_s() == 0;
  }

  gw::dds::Participant participant_;
  gw::dds::Writer<tb::ManipulatorCommand> operator_;
  gw::dds::Reader<tb::ManipulatorState> states_;
  std::string dir_, domain_, policy_;
  tb::ManipulatorState state_;
  uint64_t operator_seq_ = 0;
  std::unique_ptr<t::ChildProcess> twin_, tracker_, manipulator_, testbench_;
};

TEST_F(TestbenchSafety, OperatorsEstopAndEveryKilledProcessStopTheWire) {
  StartTwin();
  StartTracker();
  manipulator_ = std::make_unique<t::ChildProcess>(
      std::vector<std::string>{t::Executable("gw-manipulator"), "--domain", domain_,
                               "--serial-device", dir_ + "/port"},
      dir_ + "/manipulator.log");
  StartTestbench();
  ASSERT_TRUE(WaitPushing(30)) << testbench_->Output() << manipulator_->Output();

  // An operator takes over mid-episode: the policy's commands are ignored, the wire stops, the
  // testbench ends that episode and waits; given back, the testbench goes on by itself.
  Operator(tb::COMMAND_STOP);
  ASSERT_GE(Until(1.0, [](const tb::ManipulatorState& s) { return s.operator_in_control(); }), 0);
  EXPECT_GE(Until(1.0, Standing), 0) << "the operator's stop";
  Watch(1.0);
  EXPECT_TRUE(Standing(state_)) << "the policy moved the wire under an operator";
  EXPECT_TRUE(testbench_->WaitForOutput("an operator in control", 5s)) << testbench_->Output();
  Operator(tb::COMMAND_RELEASE);
  EXPECT_TRUE(WaitPushing(30)) << "the testbench did not go on after RELEASE\n"
                               << testbench_->Output();

  // An e-stop latches: the policy cannot move the wire until an operator resets it.
  Operator(tb::COMMAND_ESTOP);
  EXPECT_GE(Until(1.0, [](const tb::ManipulatorState& s) { return s.estop_latched(); }), 0);
  Watch(2.0);
  EXPECT_TRUE(state_.estop_latched());
  EXPECT_EQ(state_.mode(), tb::MANIPULATOR_ESTOP);
  EXPECT_TRUE(Standing(state_));
  Operator(tb::COMMAND_RESET_ESTOP);
  EXPECT_GE(Until(2.0, [](const tb::ManipulatorState& s) { return !s.estop_latched(); }), 0);
  Operator(tb::COMMAND_RELEASE);
  ASSERT_TRUE(WaitPushing(30)) << testbench_->Output() << manipulator_->Output();

  // SIGKILL of the testbench while it pushes: the watchdog commands the stop within two control
  // periods (it expires 0.2 s after the last command); the carriage stands once the device has
  // braked (8 mm/s at the twin's 100 mm/s^2: 0.08 s) and reported (status and state periods).
  const double two_periods_s = 2 * kPeriodS, braking_s = 0.08, reporting_s = 0.04;
  testbench_->Signal(SIGKILL);
  double stop_s = Until(
      1.0, [](const tb::ManipulatorState& s) { return s.mode() == tb::MANIPULATOR_WATCHDOG_STOP; });
  double stand_s = Until(1.0, Standing);
  std::printf("[ testbench SIGKILL ] stop commanded after %.0f ms, wire standing %.0f ms later\n",
              1e3 * stop_s, 1e3 * stand_s);
  EXPECT_GE(stop_s, 0);
  EXPECT_LE(stop_s, two_periods_s + reporting_s);
  EXPECT_GE(stand_s, 0);
  EXPECT_LE(stop_s + stand_s, two_periods_s + braking_s + reporting_s);
  EXPECT_TRUE(testbench_->WaitExit(5s).has_value());

  // SIGKILL of the tracker: the manipulator's tracking deadline (two frame periods) stops the
  // policy's motion; the testbench ends the episode for want of frames.
  StartTestbench();
  ASSERT_TRUE(WaitPushing(30)) << testbench_->Output();
  tracker_->Signal(SIGKILL);
  stand_s = Until(1.0, Standing);
  std::printf("[ tracker SIGKILL ] wire standing after %.0f ms (%s)\n", 1e3 * stand_s,
              state_.reason().c_str());
  EXPECT_GE(stand_s, 0);
  EXPECT_LE(stand_s, two_periods_s + braking_s + reporting_s) << state_.reason();
  // Whichever comes first: the testbench, without frames, stops commanding (the watchdog), or
  // the manipulator's own tracking deadline.
  EXPECT_TRUE(state_.reason().find("tracking lost") != std::string::npos ||
              state_.reason().find("watchdog") != std::string::npos)
      << state_.reason();
  EXPECT_TRUE(testbench_->WaitForOutput("no tracked frame", 5s)) << testbench_->Output();
  testbench_->Signal(SIGTERM);
  EXPECT_TRUE(testbench_->WaitExit(10s).has_value());

  // SIGKILL of the twin (the device itself, so its motion ends with it): the agent loses the
  // link, a FAULT within two periods; nothing moves until an operator re-arms.
  StartTracker();
  StartTestbench();
  ASSERT_TRUE(WaitPushing(30)) << testbench_->Output() << manipulator_->Output();
  twin_->Signal(SIGKILL);
  const double fault_s =
      Until(1.0, [](const tb::ManipulatorState& s) { return s.mode() == tb::MANIPULATOR_FAULT; });
  std::printf("[ twin SIGKILL ] FAULT after %.0f ms (%s)\n", 1e3 * fault_s, state_.fault().c_str());
  EXPECT_GE(fault_s, 0);
  EXPECT_LE(fault_s, two_periods_s);
  EXPECT_TRUE(testbench_->WaitForOutput("the manipulator: FAULT", 5s)) << testbench_->Output();
  for (auto* p : {testbench_.get(), manipulator_.get(), tracker_.get()}) p->Signal(SIGTERM);
  EXPECT_EQ(manipulator_->WaitExit(20s), 0) << manipulator_->Output();
  EXPECT_TRUE(testbench_->WaitExit(20s).has_value());
  EXPECT_EQ(tracker_->WaitExit(20s), 0);
}

}  // namespace
