// The hot paths allocate nothing once warm: a learner update (HER sampling, rate limiter, DDPG
// update, Polyak) between two weight publications, and a batch-1 policy action. Counted by replacing the global operator new of this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "learner/learner.h"
#include "tests/learner/learner_test_config.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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

  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(learner.Update(std::chrono::milliseconds(10)));
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "sampling + DDPG update allocated";
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 20; ++i) policy.Act(obs, goal);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "Policy::Act allocated";
}

}  // namespace
}  // namespace gw::learner
