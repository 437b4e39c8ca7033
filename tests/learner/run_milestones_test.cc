// RunMilestones: the first round at each success threshold, the mean of the last rounds and the
// best, from evaluation rounds given directly (the figures of a before/after table).
#include "learner/run/run_milestones.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace gw::learner {
namespace {

// (training env steps, wall_s, success) of five rounds that dip after crossing 70 %.
std::vector<EvaluationPoint> Rounds() {
  return {
      {1e5, 600, 0.30}, {2e5, 1200, 0.72}, {3e5, 1800, 0.65}, {4e5, 2400, 0.91}, {5e5, 3000, 0.85}};
}

TEST(RunMilestones, TheFirstRoundAtEachThresholdNotALaterOne) {
  const RunMilestones m = ComputeMilestones(Rounds(), {0.5, 0.7, 0.8, 0.9, 0.95}, 10);
  ASSERT_EQ(m.milestones.size(), 5u);
  EXPECT_EQ(m.rounds, 5);
  ASSERT_TRUE(m.milestones[0].first);
  EXPECT_DOUBLE_EQ(m.milestones[0].first->wall_s, 1200);  // 0.72, not the later 0.91
  ASSERT_TRUE(m.milestones[1].first);
  EXPECT_DOUBLE_EQ(m.milestones[1].first->training_env_steps, 2e5);
  ASSERT_TRUE(m.milestones[2].first);
  EXPECT_DOUBLE_EQ(m.milestones[2].first->wall_s, 2400);  // the dip to 0.65 is not 80 %
  ASSERT_TRUE(m.milestones[3].first);
  EXPECT_DOUBLE_EQ(m.milestones[3].first->wall_s, 2400);
  EXPECT_FALSE(m.milestones[4].first) << "no round reached 95 %";
}

TEST(RunMilestones, AThresholdIsReachedAtEqualityNotJustAbove) {
  const RunMilestones m = ComputeMilestones({{10, 60, 0.5}, {20, 120, 0.9}}, {0.5, 0.9}, 1);
  ASSERT_TRUE(m.milestones[0].first);
  EXPECT_DOUBLE_EQ(m.milestones[0].first->wall_s, 60);
  ASSERT_TRUE(m.milestones[1].first);
  EXPECT_DOUBLE_EQ(m.milestones[1].first->wall_s, 120);
}

TEST(RunMilestones, MeanOfTheLastRoundsAndTheEarliestBest) {
  const RunMilestones three = ComputeMilestones(Rounds(), {}, 3);
  EXPECT_EQ(three.last_rounds, 3);
  EXPECT_NEAR(three.mean_of_last, (0.65 + 0.91 + 0.85) / 3, 1e-12);
  const RunMilestones all = ComputeMilestones(Rounds(), {}, 10);
  EXPECT_EQ(all.last_rounds, 5) << "fewer rounds than asked: all of them";
  EXPECT_NEAR(all.mean_of_last, (0.30 + 0.72 + 0.65 + 0.91 + 0.85) / 5, 1e-12);
  ASSERT_TRUE(all.best);
  EXPECT_DOUBLE_EQ(all.best->wall_s, 2400);
  ASSERT_TRUE(all.last);
  EXPECT_DOUBLE_EQ(all.last->wall_s, 3000);
  const RunMilestones ties = ComputeMilestones({{1, 60, 0.8}, {2, 120, 0.8}}, {}, 10);
  EXPECT_DOUBLE_EQ(ties.best->wall_s, 60);
}

TEST(RunMilestones, NoRoundsNothingReached) {
  const RunMilestones m = ComputeMilestones({}, {0.5}, 10);
  EXPECT_EQ(m.rounds, 0);
  EXPECT_FALSE(m.milestones[0].first);
  EXPECT_FALSE(m.best);
  EXPECT_EQ(MilestoneTable({"empty"}, {m}),
            "| run | rounds | first >= 50 % | mean of last rounds | best | last |\n"
            "|---|---|---|---|---|---|\n"
            "| empty | 0 | - | - | - | - |\n");
}

TEST(RunMilestones, TheTableNamesMinutesAndSteps) {
  const RunMilestones m = ComputeMilestones(Rounds(), {0.9, 0.95}, 2);
  const std::string table = MilestoneTable({"after"}, {m});
  EXPECT_NE(table.find("| after | 5 | 40.0 min / 400k | - | 88.0 % (2) | 91.0 % at 40.0 min / "
                       "400k | 85.0 % at 50.0 min / 500k |"),
            std::string::npos)
      << table;
}

TEST(RunMilestones, RefusesThresholdsOutsideZeroToOneAndNoLastRounds) {
  EXPECT_THROW(ComputeMilestones(Rounds(), {90}, 10), std::invalid_argument);
  EXPECT_THROW(ComputeMilestones(Rounds(), {-0.1}, 10), std::invalid_argument);
  EXPECT_THROW(ComputeMilestones(Rounds(), {0.5}, 0), std::invalid_argument);
  EXPECT_THROW(MilestoneTable({"a", "b"}, {ComputeMilestones(Rounds(), {}, 1)}),
               std::invalid_argument);
}

}  // namespace
}  // namespace gw::learner
