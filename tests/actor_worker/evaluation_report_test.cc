// EvaluatePolicy when the environment fails one episode (the simulation does not converge, as
// it did for one of gw-eval's 150 liver episodes): that episode is listed with its target and
// reason and left out of the rates, the others run and are counted; before this, one failure
// ended the whole evaluation with nothing written.
#include "actor_worker/task/evaluation_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "actor_worker/simulated/sim_wire_environment.h"
#include "learner/learning/learner.h"
#include "tests/learner/learner_test_config.h"
#include "tests/sim_core/sim_fixtures.h"
#include "tests/support/child_process.h"

namespace gw::actor {
namespace {

// The simulator's environment, except that the `failing_step`-th step of episode
// `failing_episode` (both from 1) throws EnvironmentError.
class FailingEpisodeWire : public WireEnvironment {
 public:
  FailingEpisodeWire(const gw::config::TaskConfig& task, const gw::sim::VesselTree& vessel,
                     int failing_episode, int failing_step)
      : sim_(gw::sim::testing::DefaultSimConfig(), task, vessel),
        failing_episode_(failing_episode),
        failing_step_(failing_step) {}
  const gw::sim::VesselTree& vessel() const override { return sim_.vessel(); }
  Eigen::Vector2d ProjectToImage(const Eigen::Vector3d& p) const override {
    return sim_.ProjectToImage(p);
  }
  double DepthOf(const Eigen::Vector3d& p) const override { return sim_.DepthOf(p); }
  gw::sim::ActionLimits limits() const override { return sim_.limits(); }
  double control_period_s() const override { return sim_.control_period_s(); }
  const WireFrame& Reset() override {
    ++episode_;
    step_ = 0;
    return sim_.Reset();
  }
  const WireFrame& Step(const gw::sim::Action& a) override {
    if (episode_ == failing_episode_ && ++step_ == failing_step_)
      throw EnvironmentError("the wire simulation did not converge, here on purpose");
    return sim_.Step(a);
  }

 private:
  SimWireEnvironment sim_;
  int failing_episode_, failing_step_;
  int episode_ = 0, step_ = 0;
};

TEST(EvaluationReport, AnEpisodeTheEnvironmentCannotFinishIsListedAndTheOthersRun) {
  const gw::sim::VesselTree vessel(gw::sim::testing::YBifurcation(40));
  gw::config::TaskConfig task_config = gw::testing::DefaultLearnerConfig().task();
  task_config.set_max_episode_steps(12);
  NavigationTask task(task_config, std::make_unique<FailingEpisodeWire>(task_config, vessel, 2, 4),
                      1);
  const gw::learner::VectorF low = gw::learner::VectorF::Constant(2, -1), high = -low;
  gw::learner::Learner learner(gw::testing::ToyLearnerConfig(12), task.dims(), low, high);
  gw::learner::Policy policy(*learner.CurrentPolicy());

  int progress_calls = 0;
  const EvaluationReport report =
      EvaluatePolicy(&task, &policy, 3, 7, [&](int, int) { ++progress_calls; });
  ASSERT_EQ(report.branches.size(), 2u);  // the Y's two children
  EXPECT_EQ(progress_calls, 6);
  ASSERT_EQ(report.unfinished.size(), 1u);
  EXPECT_EQ(report.overall.episodes, 5);
  EXPECT_EQ(report.trajectories.size(), 5u);
  const UnfinishedEpisode& u = report.unfinished[0];
  EXPECT_EQ(u.steps, 3);        // three steps done, the fourth failed
  EXPECT_EQ(u.main_branch, 0);  // the second target of the first main branch
  EXPECT_NE(u.reason.find("did not converge"), std::string::npos);
  EXPECT_EQ(report.branches[0].episodes + report.branches[1].episodes, 5);

  const std::string text = FormatUnfinished(report, vessel);
  EXPECT_NE(text.find("1 of 6 episodes"), std::string::npos) << text;
  EXPECT_NE(text.find(vessel.branches()[u.target_branch].name), std::string::npos) << text;
  EXPECT_NE(text.find("after 3 steps"), std::string::npos) << text;

  const std::string dir = gw::testing::MakeTempDir("evaluation_report");
  WriteUnfinishedCsv(report, vessel, dir + "/unfinished.csv");
  std::ifstream in(dir + "/unfinished.csv");
  std::string header, row, extra;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "main_branch,target_branch,target_x_mm,target_y_mm,target_z_mm,steps,reason");
  EXPECT_NE(row.find("did not converge; here on purpose"), std::string::npos) << row;
  EXPECT_FALSE(std::getline(in, extra));
  std::filesystem::remove_all(dir);
}

TEST(EvaluationReport, NothingUnfinishedNothingToSay) {
  const gw::sim::VesselTree vessel(gw::sim::testing::YBifurcation(40));
  EvaluationReport report = EmptyReport(vessel, 1);
  EXPECT_EQ(FormatUnfinished(report, vessel), "");
}

// The probe-reachable split: a target counts as reachable only strictly within the radius of
// a reached tip position (as success is counted), each episode lands in exactly one column of
// its own main branch and of "all", and the CSV says the same as the table.
TEST(EvaluationReport, SplitsSuccessByWhetherTheProbeReachedTheTarget) {
  const gw::sim::VesselTree vessel(gw::sim::testing::YBifurcation(40));
  EvaluationReport report = EmptyReport(vessel, 3);
  ASSERT_EQ(report.branches.size(), 2u);
  const std::vector<Eigen::Vector3d> reached = {{0, 0, 0}, {100, 0, 0}};
  const double radius = 15;
  struct Episode {
    int main_branch;
    Eigen::Vector3d target;
    gw::learner::EpisodeOutcome outcome;
  };
  using gw::learner::EpisodeOutcome;
  const std::vector<Episode> episodes = {
      {0, {3, 4, 0}, EpisodeOutcome::kSuccess},        // 5 mm from (0, 0, 0): reachable
      {0, {0, 0, 14.9}, EpisodeOutcome::kTimeout},     // just inside
      {0, {0, 15, 0}, EpisodeOutcome::kTimeout},       // on the radius: not reachable
      {1, {100, 0, 10}, EpisodeOutcome::kSuccess},     // near the second point
      {1, {50, 0, 0}, EpisodeOutcome::kSuccess},       // 50 mm from both
      {1, {50, 50, 0}, EpisodeOutcome::kWrongBranch},  // far
  };
  for (const Episode& e : episodes) {
    EvaluatedTrajectory t;
    t.main_branch = e.main_branch;
    t.target_branch = 0;
    t.target_mm = e.target;
    t.outcome = e.outcome;
    t.duration_s = 1;
    RecordEpisode(t, 0, &report);
  }
  EXPECT_EQ(ProbeReachableTargets(report, reached, radius),
            (std::vector<bool>{true, true, false, true, false, false}));
  EXPECT_EQ(ProbeReachableTargets(report, {}, radius), std::vector<bool>(6, false));

  const ReachableSplit split = SplitByProbeReach(report, reached, radius);
  EXPECT_EQ(split.reachable[0].episodes, 2);
  EXPECT_EQ(split.reachable[0].successes, 1);
  EXPECT_EQ(split.unreached[0].episodes, 1);
  EXPECT_EQ(split.unreached[0].successes, 0);
  EXPECT_EQ(split.reachable[1].episodes, 1);
  EXPECT_EQ(split.reachable[1].successes, 1);
  EXPECT_EQ(split.unreached[1].episodes, 2);
  EXPECT_EQ(split.unreached[1].successes, 1);
  EXPECT_EQ(split.reachable_all.episodes, 3);
  EXPECT_EQ(split.reachable_all.successes, 2);
  EXPECT_EQ(split.unreached_all.episodes, 3);
  EXPECT_EQ(split.unreached_all.successes, 1);

  const std::string table = FormatReachableTable(report, split);
  EXPECT_NE(table.find(" 66.7% (2/3)"), std::string::npos) << table;  // all, reachable
  EXPECT_NE(table.find(" 33.3% (1/3)"), std::string::npos) << table;  // all, unreached

  const std::string dir = gw::testing::MakeTempDir("evaluation_reachable");
  WriteReachableCsv(report, split, dir + "/reachable.csv");
  std::ifstream in(dir + "/reachable.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0],
            "main_branch,reachable_episodes,reachable_successes,unreached_episodes,"
            "unreached_successes,policy_version");
  EXPECT_EQ(lines[1], report.branches[0].main_branch + ",2,1,1,0,3");
  EXPECT_EQ(lines[2], report.branches[1].main_branch + ",1,1,2,1,3");
  EXPECT_EQ(lines[3], "all,3,2,3,1,3");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gw::actor
