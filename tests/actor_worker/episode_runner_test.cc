// RunEpisode's exploration: until the learner has trained on data (policy version 0, the
// untrained network it publishes at start), training episodes act uniformly at random, as the
// HER baseline's warm-up does; from the first trained version on, 70 % of the actions are the
// policy's plus noise. Evaluation episodes always act as the policy says.
#include "actor_worker/task/episode_runner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "learner/learning/learner.h"
#include "tests/learner/learner_test_config.h"
#include "tests/support/point_mass_task.h"

namespace gw::actor {
namespace {

using gw::learner::PolicySnapshot;

// The untrained version-0 snapshot of a learner for the point-mass task.
PolicySnapshot UntrainedSnapshot() {
  gw::testing::PointMassTask task;
  const gw::config::LearnerConfig config = gw::testing::ToyLearnerConfig(task.max_episode_steps());
  gw::learner::VectorF low = gw::learner::VectorF::Constant(2, -1), high = -low;
  gw::learner::Learner learner(config, task.dims(), low, high);
  return *learner.CurrentPolicy();
}

// Share of training actions (all components) with |a| > 0.5 over `episodes` episodes.
double ShareOfLargeActions(const PolicySnapshot& snapshot, bool evaluation, int episodes) {
  gw::testing::PointMassTask task;
  gw::learner::Policy policy(snapshot);
  std::mt19937_64 rng(3);
  Exploration exploration;  // sigma 0.2, 30 % random: the defaults
  int large = 0, all = 0;
  for (int e = 0; e < episodes; ++e) {
    EpisodeSummary summary;
    const gw::learner::Episode episode =
        RunEpisode(&task, &policy, exploration, evaluation, &rng, &summary);
    for (int t = 0; t < episode.actions.cols(); ++t) {
      for (int k = 0; k < episode.actions.rows(); ++k) {
        large += std::abs(episode.actions(k, t)) > 0.5f;
        ++all;
      }
    }
  }
  return static_cast<double>(large) / all;
}

TEST(EpisodeRunner, TheUntrainedFirstPolicyActsUniformlyAtRandomInTraining) {
  PolicySnapshot untrained = UntrainedSnapshot();
  ASSERT_EQ(untrained.version, 0);
  // Uniform in [-1, 1]: half the actions lie beyond 0.5. An untrained network's small outputs
  // plus sigma-0.2 noise rarely do.
  EXPECT_NEAR(ShareOfLargeActions(untrained, false, 20), 0.5, 0.06);

  PolicySnapshot trained = untrained;
  trained.version = 1;  // the same network, as if trained once: the policy acts again
  EXPECT_LT(ShareOfLargeActions(trained, false, 20), 0.3);
}

TEST(EpisodeRunner, EvaluationActsAsThePolicySaysEvenBeforeTraining) {
  EXPECT_LT(ShareOfLargeActions(UntrainedSnapshot(), true, 5), 0.1);
}

}  // namespace
}  // namespace gw::actor
