// EvaluationSchedule: the paper's rounds (after every N training episodes, M evaluation
// episodes) as pure logic, checked step by step without threads, DDS or a clock.
#include "learner/run/evaluation_schedule.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace gw::learner {
namespace {

TEST(EvaluationSchedule, OpensARoundEveryNTrainingEpisodesAndNotBefore) {
  EvaluationSchedule s(750, 150);
  EXPECT_EQ(s.MaybeOpen(749, 749, 20000), nullptr);
  const EvaluationRound* r = s.MaybeOpen(750, 740, 21000);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->round, 1);
  EXPECT_EQ(r->training_episodes, 740);  // what the caller counted as taken in
  EXPECT_EQ(r->training_env_steps, 21000);
  EXPECT_TRUE(s.is_open());
  EXPECT_EQ(s.next_at_episode(), 1500);
}

TEST(EvaluationSchedule, KeepsOneRoundOpenAtATime) {
  EvaluationSchedule s(10, 3);
  ASSERT_NE(s.MaybeOpen(10, 10, 0), nullptr);
  EXPECT_EQ(s.MaybeOpen(25, 25, 0), nullptr) << "a second round while the first is open";
  EXPECT_FALSE(s.Record(EpisodeOutcome::kSuccess));
  EXPECT_FALSE(s.Record(EpisodeOutcome::kTimeout));
  const auto done = s.Record(EpisodeOutcome::kSuccess);
  ASSERT_TRUE(done);
  EXPECT_FALSE(s.is_open());
  // The next one was due at 20; at 25 it opens at once, and is round 2.
  const EvaluationRound* next = s.MaybeOpen(25, 25, 0);
  ASSERT_NE(next, nullptr);
  EXPECT_EQ(next->round, 2);
  EXPECT_EQ(s.next_at_episode(), 35);
}

TEST(EvaluationSchedule, ARoundEndsAfterItsEpisodesWithTheirSuccessRate) {
  EvaluationSchedule s(5, 4);
  ASSERT_NE(s.MaybeOpen(5, 5, 100), nullptr);
  EXPECT_FALSE(s.Record(EpisodeOutcome::kSuccess));
  EXPECT_FALSE(s.Record(EpisodeOutcome::kWrongBranch));
  EXPECT_FALSE(s.Record(EpisodeOutcome::kSuccess));
  const auto done = s.Record(EpisodeOutcome::kEntanglement);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->episodes(), 4);
  EXPECT_DOUBLE_EQ(done->success_rate, 0.5);
  EXPECT_EQ(done->outcomes[static_cast<int>(EpisodeOutcome::kSuccess)], 2);
  EXPECT_EQ(done->outcomes[static_cast<int>(EpisodeOutcome::kWrongBranch)], 1);
  EXPECT_EQ(done->outcomes[static_cast<int>(EpisodeOutcome::kEntanglement)], 1);
  EXPECT_EQ(done->training_env_steps, 100);
  EXPECT_THROW(s.Record(EpisodeOutcome::kSuccess), std::logic_error) << "no round is open";
}

TEST(EvaluationSchedule, AResumedRunGoesOnNumberingAndCounting) {
  EvaluationSchedule s(100, 2);
  s.Restore(/*rounds_started=*/3, /*next_at_episode=*/350);
  EXPECT_EQ(s.MaybeOpen(349, 349, 0), nullptr);
  const EvaluationRound* r = s.MaybeOpen(350, 350, 0);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->round, 4);
  EXPECT_EQ(s.rounds_started(), 4);
}

TEST(EvaluationSchedule, RefusesAnEmptySchedule) {
  EXPECT_THROW(EvaluationSchedule(0, 150), std::invalid_argument);
  EXPECT_THROW(EvaluationSchedule(750, 0), std::invalid_argument);
}

}  // namespace
}  // namespace gw::learner
