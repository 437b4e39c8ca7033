// gw-monitor against writers in this test process, on the test's own domain: list names the
// topics and this process, echo prints fields and CSV, hz and bw measure what is written, status
// shows every process (more than Fast DDS's default 10 instances) and keeps the one that left,
// and a monitor that stops reading never holds a reliable writer back.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"
#include "tests/support/test_participant.h"
#include "tests/support/wire_samples.h"

namespace t = gw::testing;
namespace rl = gw::rl::v2;
using namespace std::chrono_literals;

namespace {

constexpr int kActors = 12;  // more than Fast DDS's default max_instances of 10

std::string Hostname() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return host;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// This process as a small cluster: a "learner" writing TrainingStats at 20 Hz and PolicyWeights
// at 10 Hz, and kActors actors (a participant each, as in a cluster) writing heartbeats at 5 Hz,
// on a thread, until the object goes away.
class FakeCluster {
 public:
  FakeCluster()
      : participant_(t::TestParticipantOptions("learner")),
        stats_(participant_.MakeWriter<rl::TrainingStats>()),
        weights_(participant_.MakeWriter<rl::PolicyWeights>()) {
    for (int id = 0; id < kActors; ++id) {
      actors_.push_back(std::make_unique<gw::dds::Participant>(
          t::TestParticipantOptions("actor_worker:" + std::to_string(id))));
      status_.push_back(actors_.back()->MakeWriter<rl::ActorStatus>());
    }
    thread_ = std::thread([this] { Run(); });
  }
  ~FakeCluster() {
    stop_ = true;
    thread_.join();
  }
  const rl::PolicyWeights& weights() const { return weights_sample_; }

 private:
  void Run() {
    for (int tick = 0; !stop_; ++tick) {
      rl::TrainingStats stats = t::MakeTrainingStats(1);
      stats.updates(4242);
      stats_.Write(stats);
      if (tick % 2 == 0) weights_.Write(weights_sample_);
      if (tick % 4 == 0) {
        for (uint32_t id = 0; id < kActors; ++id) {
          rl::ActorStatus status = t::MakeActorStatus(id, id);
          status.state(rl::ACTOR_TRAINING);
          status.hostname(Hostname());
          status.pid(static_cast<uint32_t>(::getpid()));
          status_[id].Write(status);
        }
      }
      std::this_thread::sleep_for(50ms);
    }
  }

  gw::dds::Participant participant_;
  gw::dds::Writer<rl::TrainingStats> stats_;
  gw::dds::Writer<rl::PolicyWeights> weights_;
  std::vector<std::unique_ptr<gw::dds::Participant>> actors_;
  std::vector<gw::dds::Writer<rl::ActorStatus>> status_;
  rl::PolicyWeights weights_sample_ = t::MakePolicyWeights(9, 1000);
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class MonitorProcess : public ::testing::Test {
 protected:
  // Runs gw-monitor ARGS... --domain D to its end; its output.
  std::string Monitor(std::vector<std::string> args, int expected_rc = 0) {
    std::vector<std::string> argv = {t::Executable("gw-monitor")};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--domain", std::to_string(t::TestDomain())});
    t::ChildProcess monitor(argv, dir_ + "/monitor.log");
    const auto rc = monitor.WaitExit(60s);
    EXPECT_EQ(rc, std::optional<int>(expected_rc)) << monitor.Output();
    return monitor.Output();
  }
  std::string dir_ = t::MakeTempDir("monitor_process");
};

}  // namespace

TEST_F(MonitorProcess, ListNamesEveryTopicItsTypeAndTheProcessesBehindIt) {
  FakeCluster cluster;
  const std::string out = Monitor({"list", "--discovery-s", "3"});
  const std::string me = "learner (" + Hostname() + ", pid " + std::to_string(::getpid()) + ")";
  for (const char* topic : {"gw/rl/TrainingStats  [gw::rl::v2::TrainingStats]  writers 1",
                            "gw/rl/PolicyWeights  [gw::rl::v2::PolicyWeights]  writers 1",
                            "gw/rl/ActorStatus  [gw::rl::v2::ActorStatus]  writers 1"}) {
    EXPECT_NE(out.find(topic), std::string::npos) << topic << "\n" << out;
  }
  EXPECT_NE(out.find("    writer  " + me), std::string::npos) << out;
}

TEST_F(MonitorProcess, EchoPrintsFieldsOneFieldOrCsv) {
  FakeCluster cluster;
  const std::string all = Monitor({"echo", "TrainingStats", "--once", "--duration-s", "20"});
  EXPECT_NE(all.find("updates: 4242\n"), std::string::npos) << all;
  EXPECT_NE(all.find("---\n"), std::string::npos) << all;
  const std::string one = Monitor(
      {"echo", "gw/rl/TrainingStats", "--once", "--field", "updates", "--duration-s", "20"});
  EXPECT_EQ(one, "4242\n");
  const std::string csv = Monitor({"echo", "PolicyWeights", "--csv", "--duration-s", "3"});
  const auto lines = Lines(csv);
  ASSERT_GE(lines.size(), 3u) << csv;  // header and at least two samples in 3 s of 10 Hz
  EXPECT_EQ(lines[0].rfind("version,learner_updates,layout_id,layout,parameters,", 0), 0u)
      << lines[0];
  EXPECT_NE(lines[1].find(",[1000 floats],4000,"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find(",true,"), std::string::npos) << "crc_ok: " << lines[1];
}

// The nice value of process `pid` (/proc/PID/stat field 19), or -100 if it cannot be read.
int NiceOf(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const size_t name_end = text.rfind(')');
  if (name_end == std::string::npos) return -100;
  std::istringstream fields(text.substr(name_end + 2));  // field 3 onwards
  std::string field;
  for (int i = 3; i < 19 && fields >> field; ++i) {
  }
  int nice = -100;
  fields >> nice;
  return nice;
}

// A monitor is an observer: it runs at nice 10 (all its threads), so on a busy machine it takes
// no CPU from the learner; --nice sets another value.
TEST_F(MonitorProcess, RunsAtNiceTenUnlessToldOtherwise) {
  for (const auto& [flags, expected] :
       std::vector<std::pair<std::vector<std::string>, int>>{{{}, 10}, {{"--nice", "3"}, 3}}) {
    std::vector<std::string> argv = {
        t::Executable("gw-monitor"),    "status", "--duration-s", "20", "--domain",
        std::to_string(t::TestDomain())};
    argv.insert(argv.end(), flags.begin(), flags.end());
    t::ChildProcess monitor(argv, dir_ + "/nice.log");
    std::this_thread::sleep_for(1500ms);  // past start-up: DDS's threads exist
    EXPECT_EQ(NiceOf(monitor.pid()), expected) << monitor.Output();
    // Every thread, not only the main one (Linux keeps a nice value per thread).
    for (const auto& task :
         std::filesystem::directory_iterator("/proc/" + std::to_string(monitor.pid()) + "/task")) {
      EXPECT_EQ(NiceOf(std::stoi(task.path().filename().string())), expected)
          << "thread " << task.path().filename();
    }
    monitor.Signal(SIGTERM);
    EXPECT_EQ(monitor.WaitExit(10s), std::optional<int>(0)) << monitor.Output();
  }
}

// ManipulatorCommand's writers own it exclusively: a monitor's reader must too, or it would
// match none of them.
TEST_F(MonitorProcess, EchoReadsTheExclusivelyOwnedCommands) {
  gw::dds::Participant participant(t::TestParticipantOptions("testbench"));
  auto commands = participant.MakeWriter<gw::tb::v2::ManipulatorCommand>();
  t::ChildProcess monitor(
      {t::Executable("gw-monitor"), "echo", "ManipulatorCommand", "--once", "--field", "source",
       "--duration-s", "30", "--domain", std::to_string(t::TestDomain())},
      dir_ + "/commands.log");
  for (int i = 0; i < 300 && !monitor.WaitExit(0ms); ++i) {
    gw::tb::v2::ManipulatorCommand command = t::MakeManipulatorCommand(static_cast<uint64_t>(i));
    command.source("policy");
    commands.Write(command);
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(monitor.WaitExit(5s), std::optional<int>(0)) << monitor.Output();
  EXPECT_EQ(monitor.Output(), "policy\n");
}

TEST_F(MonitorProcess, EchoOnceWithoutAWriterSaysSoAndFails) {
  const std::string out = Monitor({"echo", "ManipulatorState", "--once", "--duration-s", "1"}, 1);
  EXPECT_NE(out.find("no sample on gw/tb/ManipulatorState within 1.0 s (0 writer(s) matched)"),
            std::string::npos)
      << out;
}

TEST_F(MonitorProcess, HzAndBwMeasureWhatIsWritten) {
  FakeCluster cluster;
  // TrainingStats every 50 ms: at most 20 Hz (a loaded machine only makes the writer slower).
  const auto hz = Lines(Monitor({"hz", "TrainingStats", "--duration-s", "4"}));
  ASSERT_FALSE(hz.empty());
  const std::string& last = hz.back();
  ASSERT_EQ(last.rfind("average rate: ", 0), 0u) << last;
  const double rate = std::atof(last.c_str() + std::string("average rate: ").size());
  EXPECT_GT(rate, 4.0) << last;
  EXPECT_LT(rate, 22.0) << last;
  // Every PolicyWeights weighs the same: the mean, min and max are its serialised size.
  const auto bw = Lines(Monitor({"bw", "PolicyWeights", "--duration-s", "4"}));
  ASSERT_FALSE(bw.empty());
  const std::string size = std::to_string(gw::dds::SerializedSize(cluster.weights()));
  EXPECT_NE(bw.back().find("message size mean " + size + " B  min " + size + " B  max " + size),
            std::string::npos)
      << bw.back() << " (expected " << size << " B)";
}

TEST_F(MonitorProcess, StatusShowsEveryActorAndKeepsTheOneThatLeft) {
  FakeCluster cluster;
  auto leaving =
      std::make_unique<gw::dds::Participant>(t::TestParticipantOptions("actor_worker:20"));
  auto leaving_status =
      std::make_unique<gw::dds::Writer<rl::ActorStatus>>(leaving->MakeWriter<rl::ActorStatus>());
  std::vector<std::string> argv = {t::Executable("gw-monitor"),
                                   "status",
                                   "--period-s",
                                   "0.5",
                                   "--duration-s",
                                   "9",
                                   "--domain",
                                   std::to_string(t::TestDomain())};
  t::ChildProcess monitor(argv, dir_ + "/status.log");
  for (int i = 0; i < 30; ++i) {  // 3 s of heartbeats, then it leaves
    rl::ActorStatus status = t::MakeActorStatus(20, 20);
    status.state(rl::ACTOR_EVALUATING);
    leaving_status->Write(status);
    std::this_thread::sleep_for(100ms);
  }
  leaving_status.reset();  // the participant lives as long as its last endpoint
  leaving.reset();
  ASSERT_EQ(monitor.WaitExit(60s), std::optional<int>(0)) << monitor.Output();
  // The last table: kActors actors, the one that left, the learner.
  const std::string out = monitor.Output();
  const std::string last = out.substr(out.rfind("role "));
  for (int id = 0; id < kActors; ++id) {
    const std::string row =
        "actor_worker  " + std::to_string(id) + std::string(id < 10 ? 4 : 3, ' ') + "TRAINING";
    EXPECT_NE(last.find(row), std::string::npos) << row << "\n" << last;
  }
  EXPECT_NE(last.find("actor_worker  20   GONE (was EVALUATING)"), std::string::npos) << last;
  EXPECT_NE(last.find("learner       -    TRAINING"), std::string::npos) << last;
}

// The monitor's readers are best effort: a monitor that stops reading (SIGSTOP) is a reader
// that never acknowledges, and a reliable writer with a small KEEP_ALL history (EpisodeChunk's,
// 8 samples) would block on it within 8 samples if it waited for the monitor.
TEST_F(MonitorProcess, AStoppedMonitorNeverHoldsAReliableWriterBack) {
  gw::dds::Participant writer_side(t::TestParticipantOptions("actor_worker:0"));
  gw::dds::Participant reader_side(t::TestParticipantOptions("learner"));
  auto writer = writer_side.MakeWriter<rl::EpisodeChunk>();
  auto reader = reader_side.MakeReader<rl::EpisodeChunk>();
  t::ChildProcess monitor({t::Executable("gw-monitor"), "echo", "EpisodeChunk", "--domain",
                           std::to_string(t::TestDomain())},
                          dir_ + "/echo.log");
  ASSERT_TRUE(writer.WaitForMatchedReaders(2, 20s)) << monitor.Output();
  // Samples reach the monitor first (best effort: those before it matched the writer are
  // lost): it is reading, then it stops.
  for (int i = 0; i < 200 && monitor.Output().find("chunk_seq") == std::string::npos; ++i) {
    ASSERT_TRUE(writer.Write(t::MakeEpisodeChunk(0)));
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_NE(monitor.Output().find("chunk_seq"), std::string::npos) << monitor.Output();
  monitor.Signal(SIGSTOP);
  std::this_thread::sleep_for(200ms);
  const auto warm_up = std::chrono::steady_clock::now() + 5s;  // take what the warm-up sent
  while (std::chrono::steady_clock::now() < warm_up && reader.WaitTakeNext(300ms)) {
  }
  int taken = 0;
  constexpr int kChunks = 200;
  for (int i = 1; i <= kChunks; ++i) {
    rl::EpisodeChunk chunk = t::MakeEpisodeChunk(static_cast<uint64_t>(i));
    chunk.chunk_seq(static_cast<uint64_t>(i));
    ASSERT_TRUE(writer.Write(chunk))
        << "chunk " << i << " blocked: the writer waits for the monitor";
    while (reader.TakeNext()) ++taken;
  }
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (taken < kChunks && std::chrono::steady_clock::now() < deadline) {
    if (reader.WaitTakeNext(200ms)) ++taken;
  }
  EXPECT_EQ(taken, kChunks);
  monitor.Signal(SIGCONT);
}

TEST_F(MonitorProcess, BadTopicsAndFieldsAreUsageErrors) {
  const std::string unknown = Monitor({"hz", "Fluoro"}, 2);
  EXPECT_NE(unknown.find("unknown topic 'Fluoro' (known: gw/rl/EpisodeChunk,"), std::string::npos)
      << unknown;
  const std::string field = Monitor({"echo", "EvalResult", "--field", "succes"}, 2);
  EXPECT_NE(field.find("gw/rl/EvalResult has no field 'succes' (its fields: actor_id,"),
            std::string::npos)
      << field;
  const std::string none = Monitor({"echo"}, 2);
  EXPECT_NE(none.find("'echo' expects one TOPIC"), std::string::npos) << none;
}
