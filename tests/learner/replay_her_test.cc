// ReplayBuffer and HerSampler: episodes stay whole through wrap-around eviction; the share of
// relabelled goals is k / (k + 1); a relabelled goal is an achieved goal of a later step of the
// same episode (future) or its last step (final); rewards and terminals follow GoalReward;
// n-step returns stop at the goal or at the episode's end.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "learner/learning/her_sampler.h"
#include "learner/learning/replay_buffer.h"

namespace gw::learner {
namespace {

const EpisodeDims kDims{3, 1, 1, 1};

// An episode whose every value encodes (episode id, step): observation = (id, t, 0),
// achieved goal = id * 1000 + t, so a sample says exactly where it came from.
Episode Tagged(int id, int transitions) {
  Episode e;
  e.observations = MatrixF::Zero(3, transitions + 1);
  e.achieved_goal_inputs.resize(1, transitions + 1);
  e.achieved_goals.resize(1, transitions + 1);
  for (int t = 0; t <= transitions; ++t) {
    e.observations(0, t) = static_cast<float>(id);
    e.observations(1, t) = static_cast<float>(t);
    e.achieved_goal_inputs(0, t) = e.achieved_goals(0, t) = static_cast<float>(id * 1000 + t);
  }
  e.actions = MatrixF::Constant(1, transitions, 0.5f);
  e.goal_input = e.goal = VectorF::Constant(1, -1.0f);  // never reached
  return e;
}

TEST(ReplayBuffer, EvictsWholeEpisodesOldestFirst) {
  ReplayBuffer buffer(kDims, 100);
  int64_t expected_live = 0;
  for (int id = 1; id <= 40; ++id) {
    const int t = 5 + (id * 7) % 13;
    buffer.Insert(Tagged(id, t));
    buffer.Read([&](const ReplayStorage& s) {
      // Every live episode's slots are intact and tagged with its id.
      int64_t live = 0;
      for (const ReplayEpisodeRecord& r : s.live) {
        const float tag = s.observations(0, r.start_slot);
        for (int64_t k = r.start_slot; k <= r.start_slot + r.transitions; ++k) {
          ASSERT_EQ(s.observations(0, k), tag);
          ASSERT_EQ(s.observations(1, k), static_cast<float>(k - r.start_slot));
          ASSERT_EQ(s.episode_start[k], r.start_slot);
          ASSERT_EQ(s.episode_transitions[k], r.transitions);
        }
        live += r.transitions;
      }
      ASSERT_EQ(live, s.live_transitions);
      // Live episodes are the newest ones, consecutive ids ending at `id`.
      ASSERT_EQ(s.observations(0, s.live.back().start_slot), static_cast<float>(id));
      for (size_t i = 1; i < s.live.size(); ++i) {
        ASSERT_EQ(s.observations(0, s.live[i].start_slot),
                  s.observations(0, s.live[i - 1].start_slot) + 1);
      }
      expected_live = live;
    });
  }
  EXPECT_EQ(buffer.live_transitions(), expected_live);
  EXPECT_LE(buffer.live_transitions(), 100);
  EXPECT_GT(buffer.live_transitions(), 50);
}

TEST(ReplayBuffer, RefusesMalformedEpisodes) {
  ReplayBuffer buffer(kDims, 100);
  Episode e = Tagged(1, 5);
  e.actions(0, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(buffer.Insert(e), std::invalid_argument);
  Episode wide = Tagged(1, 5);
  wide.observations = MatrixF::Zero(4, 6);
  EXPECT_THROW(buffer.Insert(wide), std::invalid_argument);
  EXPECT_THROW(buffer.Insert(Tagged(1, 150)), std::invalid_argument);
  EXPECT_EQ(buffer.live_transitions(), 0);
}

TEST(HerSampler, FutureGoalsComeFromLaterStepsOfTheSameEpisode) {
  ReplayBuffer buffer(kDims, 10000);
  for (int id = 1; id <= 30; ++id) buffer.Insert(Tagged(id, 10 + id % 7));
  HerSampler sampler(gw::config::HerConfig::FUTURE, 4, GoalReward{0.5, -1, 1}, 1, 0.98);
  std::mt19937_64 rng(3);
  TransitionBatch batch;
  batch.Resize(kDims, 256);
  int relabelled = 0, total = 0;
  for (int round = 0; round < 40; ++round) {
    sampler.Sample(buffer, &rng, &batch);
    for (int i = 0; i < batch.size(); ++i) {
      const int id = static_cast<int>(batch.observations(0, i));
      const int t = static_cast<int>(batch.observations(1, i));
      // o' is the next step of the same episode.
      ASSERT_EQ(batch.next_observations(0, i), static_cast<float>(id));
      ASSERT_EQ(batch.next_observations(1, i), static_cast<float>(t + 1));
      const float g = batch.goals(0, i);
      ASSERT_EQ(batch.goal_inputs(0, i), g);
      ++total;
      if (g == -1.0f) {
        ASSERT_EQ(batch.rewards(0, i), -1.0f);
        ASSERT_EQ(batch.terminals(0, i), 0.0f);
        continue;
      }
      ++relabelled;
      const int goal_id = static_cast<int>(g) / 1000, goal_t = static_cast<int>(g) % 1000;
      ASSERT_EQ(goal_id, id);
      ASSERT_GE(goal_t, t + 1);
      ASSERT_LE(goal_t, 10 + id % 7);
      // Reached iff the relabelled goal is the very next achieved goal (radius 0.5).
      const bool reached = goal_t == t + 1;
      ASSERT_EQ(batch.terminals(0, i), reached ? 1.0f : 0.0f);
      ASSERT_EQ(batch.rewards(0, i), reached ? 0.0f : -1.0f);
      ASSERT_EQ(batch.discounts(0, i), reached ? 0.0f : 0.98f);
    }
  }
  EXPECT_NEAR(static_cast<double>(relabelled) / total, 0.8, 0.02);
}

// n-step targets: R = sum of gamma^k r over m = min(n, steps to the goal, steps to the end)
// steps, o' = o_(t+m), discount gamma^m, or 0 where the goal was reached.
TEST(HerSampler, NStepReturnsStopAtTheGoalOrTheEpisodeEnd) {
  constexpr int kSteps = 3;
  constexpr float kGamma = 0.9f;
  ReplayBuffer buffer(kDims, 10000);
  for (int id = 1; id <= 30; ++id) buffer.Insert(Tagged(id, 6 + id % 5));
  HerSampler sampler(gw::config::HerConfig::FUTURE, 4, GoalReward{0.5, -1, 1}, kSteps, kGamma);
  std::mt19937_64 rng(4);
  TransitionBatch batch;
  batch.Resize(kDims, 256);
  int cut_by_goal = 0, cut_by_end = 0, full = 0;
  for (int round = 0; round < 20; ++round) {
    sampler.Sample(buffer, &rng, &batch);
    for (int i = 0; i < batch.size(); ++i) {
      const int id = static_cast<int>(batch.observations(0, i));
      const int t = static_cast<int>(batch.observations(1, i));
      const int transitions = 6 + id % 5;
      const float g = batch.goals(0, i);
      const int goal_t = g == -1.0f ? 1 << 20 : static_cast<int>(g) % 1000;
      const int m = std::min({kSteps, goal_t - t, transitions - t});
      const bool reached = goal_t <= t + kSteps && goal_t <= transitions;
      float expected_return = 0, discount = 1;
      for (int k = 0; k < m; ++k) {
        const bool hit = reached && k == m - 1;
        expected_return += discount * (hit ? 0.0f : -1.0f);
        discount *= kGamma;
      }
      ASSERT_EQ(batch.next_observations(1, i), static_cast<float>(t + m)) << "t " << t;
      ASSERT_EQ(batch.next_achieved_goals(0, i), static_cast<float>(id * 1000 + t + m));
      ASSERT_FLOAT_EQ(batch.rewards(0, i), expected_return) << "t " << t << " m " << m;
      ASSERT_EQ(batch.terminals(0, i), reached ? 1.0f : 0.0f);
      ASSERT_FLOAT_EQ(batch.discounts(0, i), reached ? 0.0f : discount);
      if (reached && m < kSteps) ++cut_by_goal;
      if (!reached && m < kSteps) ++cut_by_end;
      if (m == kSteps) ++full;
    }
  }
  // Every branch of the stopping rule was exercised.
  EXPECT_GT(cut_by_goal, 100);
  EXPECT_GT(cut_by_end, 100);
  EXPECT_GT(full, 100);
}

TEST(HerSampler, FinalAndNoneStrategies) {
  ReplayBuffer buffer(kDims, 1000);
  buffer.Insert(Tagged(1, 12));
  std::mt19937_64 rng(5);
  TransitionBatch batch;
  batch.Resize(kDims, 512);
  HerSampler final_sampler(gw::config::HerConfig::FINAL, 4, GoalReward{0.5, -1, 1}, 1, 0.98);
  final_sampler.Sample(buffer, &rng, &batch);
  for (int i = 0; i < batch.size(); ++i) {
    const float g = batch.goals(0, i);
    EXPECT_TRUE(g == -1.0f || g == 1012.0f) << g;
  }
  HerSampler none(gw::config::HerConfig::NONE, 4, GoalReward{0.5, -1, 1}, 1, 0.98);
  none.Sample(buffer, &rng, &batch);
  EXPECT_EQ(batch.goals.maxCoeff(), -1.0f);
}

}  // namespace
}  // namespace gw::learner
