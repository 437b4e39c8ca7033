// gw-train-local and gw-eval as a user runs them, on the liver model with short episodes:
// train, Ctrl-C (a final checkpoint, exit 0), --resume (continues from that checkpoint, the CSV
// files grow, evaluation rounds continue), then gw-eval on the run (its per-episode rows add up
// to its table); a run dir on a disk that fills up; bad input meets clear errors.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"
#include "learner/learning/checkpoint.h"
#include "tests/support/child_process.h"
#include "tests/support/small_disk.h"

namespace {

using namespace std::chrono_literals;
namespace t = gw::testing;
namespace fs = std::filesystem;

std::string Bin(const std::string& name) { return t::ExecutableDir() + "/" + name; }
std::string Source(const std::string& rel) {
  const char* s = std::getenv("GWNAV_SOURCE_DIR");
  return std::string(s ? s : ".") + "/" + rel;
}

int Lines(const fs::path& p) {
  std::ifstream in(p);
  int n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

std::vector<std::vector<std::string>> CsvRows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// gw-eval's per-episode rows add up to its per-branch table, and every target lies in the
// subtree of its main branch (the liver's side branches are named after their vein).
void ExpectEpisodesAgreeWithTable(const fs::path& eval_dir) {
  std::map<std::string, std::pair<int, int>> counted;  // main branch -> (episodes, successes)
  for (const auto& row : CsvRows(eval_dir / "episodes.csv")) {
    ASSERT_EQ(row.size(), 10u);
    EXPECT_EQ(row[2].rfind(row[1], 0), 0u) << row[2] << " is not in " << row[1];
    EXPECT_TRUE(row[6] == "success" || row[6] == "wrong_branch" || row[6] == "entanglement" ||
                row[6] == "timeout")
        << row[6];
    EXPECT_GE(std::stoi(row[7]), 1);
    EXPECT_LE(std::stoi(row[7]), 15);
    ++counted[row[1]].first;
    counted[row[1]].second += row[6] == "success";
  }
  for (const auto& row : CsvRows(eval_dir / "evaluation.csv")) {
    if (row[0] == "all") continue;
    ASSERT_TRUE(counted.count(row[0])) << row[0];
    EXPECT_EQ(counted[row[0]].first, std::stoi(row[1])) << row[0];
    EXPECT_EQ(counted[row[0]].second, std::stoi(row[4])) << row[0];
  }
}

// reachable.csv: one row per vein and "all"; every vein's episodes land in one of its two
// columns, and "all" is the sum of the veins.
void ExpectReachableSplitCoversEveryEpisode(const fs::path& eval_dir, int per_branch) {
  std::ifstream in(eval_dir / "reachable.csv");
  ASSERT_TRUE(in) << "no reachable.csv in " << eval_dir;
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "main_branch,reachable_episodes,reachable_successes,unreached_episodes,"
            "unreached_successes,policy_version");
  int veins = 0, sums[4] = {};
  for (const auto& row : CsvRows(eval_dir / "reachable.csv")) {
    ASSERT_EQ(row.size(), 6u);
    int v[4];
    for (int k = 0; k < 4; ++k) v[k] = std::stoi(row[1 + k]);
    EXPECT_LE(v[1], v[0]) << row[0];
    EXPECT_LE(v[3], v[2]) << row[0];
    if (row[0] == "all") {
      EXPECT_EQ(veins, 3);
      for (int k = 0; k < 4; ++k) EXPECT_EQ(v[k], sums[k]) << "all, column " << k;
    } else {
      ++veins;
      EXPECT_EQ(v[0] + v[2], per_branch) << row[0];
      for (int k = 0; k < 4; ++k) sums[k] += v[k];
    }
  }
  EXPECT_EQ(veins, 3);
}

class TrainLocalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = t::MakeTempDir("gw_train_local");
    gw::config::LearnerConfig learner;
    gw::config::LoadConfigFile(Source("deploy/config/learner.pbtxt"), &learner);
    gw::config::ActorWorkerConfig actor;
    gw::config::LoadConfigFile(Source("deploy/config/actor_worker.pbtxt"), &actor);
    for (gw::config::TaskConfig* task : {learner.mutable_task(), actor.mutable_task()}) {
      task->set_max_episode_steps(15);
    }
    learner.mutable_replay()->set_capacity(20000);
    learner.mutable_replay()->set_min_size_to_sample(100);
    learner.mutable_evaluation()->set_every_training_episodes(8);
    learner.mutable_evaluation()->set_episodes(3);
    learner.mutable_checkpoint()->set_every_s(2);
    std::ofstream(dir_ + "/learner.pbtxt") << gw::config::ConfigToText(learner);
    std::ofstream(dir_ + "/actor.pbtxt") << gw::config::ConfigToText(actor);
    actor.mutable_task()->set_max_episode_steps(16);
    std::ofstream(dir_ + "/other_actor.pbtxt") << gw::config::ConfigToText(actor);
  }
  std::vector<std::string> Train(std::vector<std::string> extra) {
    std::vector<std::string> argv{Bin("gw-train-local"),
                                  "--config",
                                  dir_ + "/learner.pbtxt",
                                  "--actor-config",
                                  dir_ + "/actor.pbtxt",
                                  "--environments",
                                  "1",
                                  "--progress-period-s",
                                  "1"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }
  std::string dir_;
};

TEST_F(TrainLocalCli, InterruptResumeAndEvaluate) {
  const std::string run = dir_ + "/run";
  {
    t::ChildProcess p(Train({"--run-dir", run}), dir_ + "/first.log");
    ASSERT_TRUE(p.WaitForOutput("evaluation round 2", 240s)) << p.Output();
    p.Signal(SIGINT);
    ASSERT_EQ(p.WaitExit(60s), 0) << p.Output();
    EXPECT_NE(p.Output().find("stop requested"), std::string::npos);
  }
  const auto first = gw::learner::ListCheckpoints(run);
  ASSERT_FALSE(first.empty());
  const auto c1 = gw::learner::ReadCheckpointFile(first.front());
  EXPECT_GT(c1.updates(), 0);
  EXPECT_GE(c1.progress().evaluation_rounds(), 2);
  for (const char* f : {"config.pbtxt", "metrics.csv", "episodes.csv", "evaluations.csv",
                        "learning_curve.png", "policy.onnx"}) {
    EXPECT_TRUE(fs::exists(fs::path(run) / f)) << f;
  }
  const int metrics_rows = Lines(fs::path(run) / "metrics.csv");
  const int episode_rows = Lines(fs::path(run) / "episodes.csv");

  {
    const std::string more = std::to_string(c1.progress().training_env_steps() + 300);
    t::ChildProcess p(Train({"--resume", run, "--max-env-steps", more}), dir_ + "/second.log");
    ASSERT_EQ(p.WaitExit(240s), 0) << p.Output();
    EXPECT_NE(p.Output().find("resumed"), std::string::npos) << p.Output();
  }
  const auto c2 = gw::learner::ReadCheckpointFile(gw::learner::ListCheckpoints(run).front());
  EXPECT_GT(c2.updates(), c1.updates());
  EXPECT_GE(c2.progress().training_env_steps(), c1.progress().training_env_steps() + 300);
  EXPECT_GE(c2.progress().training_episodes(), c1.progress().training_episodes());
  EXPECT_GT(c2.replay().live_transitions(), c1.replay().live_transitions());
  EXPECT_GT(Lines(fs::path(run) / "metrics.csv"), metrics_rows);
  EXPECT_GT(Lines(fs::path(run) / "episodes.csv"), episode_rows);

  {
    // A short probe (40 steps per branch) keeps the test quick; the split's arithmetic is
    // evaluation_report_test's.
    t::ChildProcess p({Bin("gw-eval"), "--run-dir", run, "--actor-config", dir_ + "/actor.pbtxt",
                       "--targets-per-branch", "2", "--probe-max-steps", "40"},
                      dir_ + "/eval.log");
    ASSERT_EQ(p.WaitExit(240s), 0) << p.Output();
    EXPECT_NE(p.Output().find("vena_hepatica_dextra"), std::string::npos) << p.Output();
    EXPECT_NE(p.Output().find("probe-reachable"), std::string::npos) << p.Output();
  }
  EXPECT_EQ(Lines(fs::path(run) / "eval" / "evaluation.csv"), 1 + 3 + 1);  // header, 3 veins, all
  EXPECT_EQ(Lines(fs::path(run) / "eval" / "episodes.csv"), 1 + 3 * 2);    // header, 2 per vein
  EXPECT_TRUE(fs::exists(fs::path(run) / "eval" / "trajectories.png"));
  ExpectEpisodesAgreeWithTable(fs::path(run) / "eval");
  ExpectReachableSplitCoversEveryEpisode(fs::path(run) / "eval", 2);
}

int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Polls until `needle` occurs at least `times` times in the process's output.
bool WaitForCount(const t::ChildProcess& p, const std::string& needle, int times,
                  std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (Count(p.Output(), needle) >= times) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

// The updates count in every "checkpoint ckpt-<updates>.gwck not written" line.
std::vector<int64_t> FailedCheckpointUpdates(const std::string& output) {
  std::vector<int64_t> updates;
  const std::string marker = "checkpoint ckpt-";
  for (size_t at = output.find(marker); at != std::string::npos; at = output.find(marker, at + 1)) {
    const size_t end = output.find('\n', at);
    if (output.substr(at, end - at).find("not written") == std::string::npos) continue;
    updates.push_back(std::stoll(output.substr(at + marker.size(), 12)));
  }
  return updates;
}

// The run directory on a small disk that fills up while training goes on: periodic checkpoints
// fail with a warning, training does not stop, the last good checkpoint stays whole, and with
// room again checkpoints are written again. Then the newest checkpoint is damaged and the
// resumed run starts from the one before it.
TEST_F(TrainLocalCli, AFullDiskWarnsAndTrainingGoesOnThenADamagedNewestIsPassedOver) {
  std::string why;
  if (!t::SmallDisk::Available(&why)) GTEST_SKIP() << why;
  const std::string run = dir_ + "/run";
  fs::create_directories(run);
  const t::SmallDisk disk(run, 64 << 20);
  {
    t::ChildProcess p(Train({"--run-dir", run}), dir_ + "/full.log");
    ASSERT_TRUE(WaitForCount(p, " holds replay ", 1, 240s)) << p.Output();
    const std::string filler = disk.FillUp();
    ASSERT_TRUE(WaitForCount(p, " not written: ", 2, 60s)) << p.Output();
    const std::vector<int64_t> failed = FailedCheckpointUpdates(p.Output());
    ASSERT_GE(failed.size(), 2u);
    EXPECT_GT(failed[1], failed[0]) << "no learner updates between two failed checkpoints";
    EXPECT_NE(p.Output().find("No space left on device"), std::string::npos) << p.Output();
    EXPECT_FALSE(p.WaitExit(0ms).has_value()) << p.Output();  // still training
    // The last good checkpoint is whole, nothing half-written beside it.
    const auto good = gw::learner::ListCheckpoints(run);
    ASSERT_FALSE(good.empty());
    EXPECT_NO_THROW(gw::learner::ReadCheckpointFile(good.front()));
    for (const auto& e : fs::directory_iterator(fs::path(run) / "checkpoints")) {
      EXPECT_EQ(e.path().filename().string().rfind(".ckpt-", 0), std::string::npos)
          << e.path() << " left by a failed write";
    }
    fs::remove(filler);
    const int written = Count(p.Output(), " holds replay ");
    ASSERT_TRUE(WaitForCount(p, " holds replay ", written + 1, 60s)) << p.Output();
    p.Signal(SIGINT);
    ASSERT_EQ(p.WaitExit(60s), 0) << p.Output();
  }
  const auto checkpoints = gw::learner::ListCheckpoints(run);
  ASSERT_GE(checkpoints.size(), 2u);
  const auto previous = gw::learner::ReadCheckpointFile(checkpoints[1]);
  EXPECT_GT(gw::learner::ReadCheckpointFile(checkpoints[0]).updates(), previous.updates());

  // Half of the newest checkpoint is lost (a disk that failed under it).
  fs::resize_file(checkpoints[0], fs::file_size(checkpoints[0]) / 2);
  {
    const std::string more = std::to_string(previous.progress().training_env_steps() + 100);
    t::ChildProcess p(Train({"--resume", run, "--max-env-steps", more}), dir_ + "/resume.log");
    ASSERT_EQ(p.WaitExit(240s), 0) << p.Output();
    EXPECT_NE(p.Output().find("checkpoint refused: " + checkpoints[0].string() + ": truncated"),
              std::string::npos)
        << p.Output();
    EXPECT_NE(p.Output().find("resuming from " + checkpoints[1].string()), std::string::npos)
        << p.Output();
    EXPECT_NE(p.Output().find("resumed at " + std::to_string(previous.updates()) + " updates"),
              std::string::npos)
        << p.Output();
    EXPECT_NE(p.Output().find("replay " + std::to_string(previous.replay().live_transitions()) +
                              " transitions"),
              std::string::npos)
        << p.Output();
  }
  EXPECT_TRUE(fs::exists(checkpoints[0].string() + ".refused"));
}

TEST_F(TrainLocalCli, BadInputMeetsClearErrors) {
  {
    fs::create_directories(dir_ + "/empty");
    t::ChildProcess p(Train({"--resume", dir_ + "/empty"}), dir_ + "/resume.log");
    EXPECT_EQ(p.WaitExit(60s), 1);
    EXPECT_NE(p.Output().find("holds no checkpoint"), std::string::npos) << p.Output();
  }
  {
    t::ChildProcess p({Bin("gw-train-local"), "--config", dir_ + "/learner.pbtxt", "--actor-config",
                       dir_ + "/other_actor.pbtxt", "--run-dir", dir_ + "/never"},
                      dir_ + "/mismatch.log");
    EXPECT_EQ(p.WaitExit(60s), 2);
    EXPECT_NE(p.Output().find("task blocks"), std::string::npos) << p.Output();
    EXPECT_FALSE(fs::exists(dir_ + "/never"));
  }
  {
    std::ofstream(dir_ + "/broken.gwck") << "GWCK but nothing after it";
    t::ChildProcess p({Bin("gw-eval"), "--checkpoint", dir_ + "/broken.gwck"}, dir_ + "/ev.log");
    EXPECT_EQ(p.WaitExit(60s), 1);
    EXPECT_NE(p.Output().find("broken.gwck"), std::string::npos) << p.Output();
  }
}

}  // namespace
