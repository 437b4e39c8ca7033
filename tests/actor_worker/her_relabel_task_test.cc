// HER relabelling against the task itself: for relabelled transitions sampled from a real
// simulated episode, replaying the same actions with the relabelled goal as the task's target
// gives, over steps t + 1 .. t + m of the sampler's n-step return, exactly the rewards (their
// discounted sum), the terminal flag and the achieved goal the sampler computed.
#include <gtest/gtest.h>

#include "actor_worker/simulated/sim_wire_environment.h"
#include "actor_worker/task/episode_runner.h"
#include "actor_worker/task/navigation_task.h"
#include "learner/learning/her_sampler.h"
#include "tests/learner/learner_test_config.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::actor {
namespace {

TEST(HerRelabelling, RewardOfARelabelledGoalIsWhatTheTaskPays) {
  const gw::sim::VesselTree vessel(gw::sim::testing::YBifurcation(40));
  gw::config::TaskConfig task_config = gw::testing::DefaultLearnerConfig().task();
  task_config.set_max_episode_steps(40);
  task_config.set_success_radius_mm(4);  // small, so relabelled goals are hit and missed
  auto task = MakeSimNavigationTask(task_config, gw::sim::testing::DefaultSimConfig(), vessel, 1);
  std::mt19937_64 rng(9);
  // A pushing random walk: the tip moves several mm over the episode.
  Exploration random_only{0.2, 1.0, 1.0};
  GoalStep first = task->ResetWithTarget(Eigen::Vector3d(0, 0, 500), 0);  // unreachable
  gw::learner::Episode episode =
      ContinueEpisode(task.get(), first, nullptr, random_only, false, &rng, nullptr);
  ASSERT_EQ(episode.transitions(), 40);

  gw::learner::ReplayBuffer buffer(task->dims(), 1000);
  buffer.Insert(episode);
  constexpr int kReturnSteps = 3;
  constexpr float kGamma = 0.9f;
  gw::learner::HerSampler sampler(gw::config::HerConfig::FUTURE, 4, task->reward(), kReturnSteps,
                                  kGamma);
  gw::learner::TransitionBatch batch;
  batch.Resize(task->dims(), 64);
  sampler.Sample(buffer, &rng, &batch);

  int checked = 0, reached = 0;
  for (int i = 0; i < batch.size() && checked < 12; ++i) {
    if (batch.goals(0, i) == 0.0f && batch.goals(2, i) == 500.0f) continue;  // not relabelled
    // Which step is this? Match the observation in the episode.
    int t = -1;
    for (int k = 0; k < episode.transitions(); ++k) {
      if (episode.observations.col(k) == batch.observations.col(i)) t = k;
    }
    ASSERT_GE(t, 0);
    // Replay the episode's actions with the relabelled goal as the target; the task pays the
    // rewards of steps t + 1 .. t + m, m <= n ending where it reaches the goal or runs out.
    GoalStep s = task->ResetWithTarget(batch.goals.col(i).cast<double>(), 0);
    bool ended_early = false;
    float task_return = 0, discount = 1;
    for (int k = 0; k < t + kReturnSteps && k < episode.transitions(); ++k) {
      s = task->Step(episode.actions.col(k));
      if (k < t && s.done) ended_early = true;
      if (ended_early) break;
      if (k >= t) {
        task_return += discount * task->reward().Reward(s.reached);
        discount *= kGamma;
        if (s.done) break;
      }
    }
    if (ended_early) continue;  // the task would have stopped before step t + 1
    EXPECT_FLOAT_EQ(task_return, batch.rewards(0, i)) << "transition " << t;
    EXPECT_EQ(s.reached ? 1.0f : 0.0f, batch.terminals(0, i)) << "transition " << t;
    EXPECT_FLOAT_EQ(s.reached ? 0.0f : discount, batch.discounts(0, i)) << "transition " << t;
    EXPECT_EQ(*s.achieved_goal, batch.next_achieved_goals.col(i)) << "transition " << t;
    reached += s.reached;
    ++checked;
  }
  EXPECT_GE(checked, 8);
  EXPECT_GT(reached, 0) << "no relabelled goal was reached: the test would prove little";
}

}  // namespace
}  // namespace gw::actor
