// LoadRunHistory on a run directory written here: columns by name, a half-written row left
// out, Table 1 of the newest whole round, and clear errors for what is not a run directory.
#include "deploy/monitor/dashboard/run_history.h"

#include <gtest/gtest.h>

#include <fstream>

#include "deploy/runtime/run_main.h"
#include "tests/support/child_process.h"
#include "tests/support/edited_config.h"

namespace m = gw::monitor;
namespace t = gw::testing;

namespace {

void Write(const std::string& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
}

const m::BranchOutcomes* Row(const m::Table1& table, const std::string& branch) {
  for (const auto& row : table.branches) {
    if (row.branch == branch) return &row;
  }
  return nullptr;
}

}  // namespace

TEST(RunHistory, ReadsMetricsEvaluationsAndTheNewestRoundsTable) {
  const std::string dir = t::MakeTempDir("run_history");
  // Columns in another order than the learner writes them: found by name.
  Write(dir + "/metrics.csv",
        "training_env_steps,wall_s,updates_per_s,env_steps_per_s,replay_transitions,critic_loss,"
        "actor_loss,q_mean,train_success_rate_100,updates,policy_version\n"
        "1000,5.0,100,900,1000,0.5,1.5,-2.0,0.10,400,4\n"
        "2000,10.0,110,950,2000,0.6,1.6,-2.5,0.20,900,9\n"
        "3000,15.0,120");  // killed mid-row
  Write(dir + "/evaluations.csv",
        "round,training_env_steps,training_episodes,updates,wall_s,success_rate,success,"
        "wrong_branch,entanglement,timeout\n"
        "1,1500,40,600,7.5,0.25,1,1,1,1\n");
  // The learner's effective config, with rounds of 3 episodes.
  t::WriteDefaultConfigWith("learner", "episodes: 150", "episodes: 3", dir + "/config.pbtxt");
  // Two whole rounds of 3 and one begun: the table is the second round's.
  Write(dir + "/episodes.csv",
        "wall_s,kind,episode,outcome,steps,target,policy_version,rotation_sign_changes,actor,"
        "actor_episode\n"
        "1,evaluation,1,timeout,300,left,1,-1,-1,-1\n"
        "1,evaluation,2,timeout,300,left,1,-1,-1,-1\n"
        "1,evaluation,3,timeout,300,right,1,-1,-1,-1\n"
        "2,training,1,success,30,,1,-1,0,7\n"
        "3,evaluation,4,success,20,left,2,-1,-1,-1\n"
        "3,evaluation,5,wrong_branch,80,right,2,-1,-1,-1\n"
        "3,evaluation,6,entanglement,90,right,2,-1,-1,-1\n"
        "4,evaluation,7,success,25,left,3,-1,-1,-1\n");
  const m::RunHistory history = m::LoadRunHistory(dir);
  ASSERT_EQ(history.metrics.size(), 2u);
  EXPECT_DOUBLE_EQ(history.metrics[1].wall_s, 10.0);
  EXPECT_DOUBLE_EQ(history.metrics[1].env_steps, 2000);
  EXPECT_DOUBLE_EQ(history.metrics[1].updates_per_s, 110);
  EXPECT_DOUBLE_EQ(history.metrics[1].q_mean, -2.5);
  EXPECT_DOUBLE_EQ(history.metrics[0].train_success, 0.10);
  ASSERT_EQ(history.evaluations.size(), 1u);
  EXPECT_EQ(history.evaluations[0].round, 1);
  EXPECT_DOUBLE_EQ(history.evaluations[0].success, 0.25);

  const m::Table1& table = history.table1;
  EXPECT_EQ(table.round, 2);
  EXPECT_EQ(table.round_episodes, 3);
  EXPECT_EQ(table.episodes, 3);
  ASSERT_EQ(table.branches.size(), 3u);
  EXPECT_EQ(table.branches.back().branch, "all");
  const auto* left = Row(table, "left");
  const auto* right = Row(table, "right");
  ASSERT_TRUE(left && right);
  EXPECT_EQ(left->episodes, 1);
  EXPECT_EQ(left->success, 1);
  EXPECT_EQ(right->wrong_branch, 1);
  EXPECT_EQ(right->entanglement, 1);
  EXPECT_EQ(Row(table, "all")->episodes, 3);
}

TEST(RunHistory, AFolderThatIsNotARunIsAnInputErrorNamingIt) {
  try {
    m::LoadRunHistory("/nonexistent/run");
    FAIL();
  } catch (const gw::deploy::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/run does not exist"), std::string::npos)
        << error.what();
  }
  const std::string empty = t::MakeTempDir("run_history_empty");
  try {
    m::LoadRunHistory(empty);
    FAIL();
  } catch (const gw::deploy::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("no metrics.csv"), std::string::npos) << error.what();
  }
}
