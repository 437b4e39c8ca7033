// The hot paths allocate nothing once warm: a learner update (HER sampling, rate limiter, DDPG
// update, Polyak) between two weight publications, and a batch-1 policy action. Counted by
// tests/support/allocation_counter (a counting malloc: new, Eigen, and every library).
#include <gtest/gtest.h>

#include "learner/learning/learner.h"
#include "tests/learner/learner_test_config.h"
#include "tests/support/allocation_counter.h"

namespace gw::learner {
namespace {

TEST(LearnerAllocation, UpdatesAndActionsAllocateNothing) {
  gw::config::LearnerConfig c = gw::testing::DefaultLearnerConfig();
  c.mutable_replay()->set_capacity(20000);
  c.mutable_replay()->set_min_size_to_sample(100);
  c.mutable_rate_limiter()->set_error_buffer(1e9);
  c.set_publish_weights_every_updates(1000000);
  const EpisodeDims dims{34, 2, 3, 2};
  Learner learner(c, dims, VectorF::Constant(2, -1), VectorF::Constant(2, 1));
  std::mt19937_64 rng(1);
  Episode e;
  e.observations = MatrixF::Random(34, 301);
  e.achieved_goal_inputs = MatrixF::Random(2, 301);
  e.achieved_goals = MatrixF::Random(3, 301) * 20;
  e.actions = MatrixF::Random(2, 300);
  e.goal_input = VectorF::Random(2);
  e.goal = VectorF::Random(3);
  ASSERT_TRUE(learner.AdmitInsert(300, std::chrono::milliseconds(10)));
  ASSERT_EQ(learner.Ingest(e), "");
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(learner.Update(std::chrono::milliseconds(10)));
  Policy policy(*learner.CurrentPolicy());
  const VectorF obs = VectorF::Random(34), goal = VectorF::Random(2);
  policy.Act(obs, goal);

  // The counter sees malloc, new and aligned allocations (else the zeros below prove nothing),
  // and an Eigen temporary of the kind a careless update would make.
  ASSERT_EQ(gw::testing::ProbeAllocations(), 3);
  gw::testing::StartCountingAllocations();
  const MatrixF temporary = e.observations * e.observations.transpose();
  EXPECT_GE(gw::testing::StopCountingAllocations(), 1) << temporary.sum();

  gw::testing::StartCountingAllocations();
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(learner.Update(std::chrono::milliseconds(10)));
  EXPECT_EQ(gw::testing::StopCountingAllocations(), 0) << "sampling + DDPG update allocated";
  gw::testing::StartCountingAllocations();
  for (int i = 0; i < 20; ++i) policy.Act(obs, goal);
  EXPECT_EQ(gw::testing::StopCountingAllocations(), 0) << "Policy::Act allocated";
}

}  // namespace
}  // namespace gw::learner
