// The whole learning stack on a sparse-reward toy: a 2-D point mass must learn to reach random
// goals (>= 95 % of 100 noise-free evaluation episodes) through TrainLocally, the classes the
// liver runs use. Random actions reach about 10 %; without HER's relabelling a -1 every step
// teaches nothing, so this fails if relabelling, rewards, targets or gradients are wrong.
#include <gtest/gtest.h>

#include <iostream>

#include "actor_worker/local/local_trainer.h"
#include "learner/learning/checkpoint.h"
#include "tests/learner/learner_test_config.h"
#include "tests/support/child_process.h"
#include "tests/support/point_mass_task.h"

namespace {

TEST(PointMassLearning, ReachesNinetyFivePercentSuccess) {
  gw::actor::LocalTrainerOptions o;
  o.learner = gw::testing::ToyLearnerConfig(50);
  o.learner.mutable_task()->set_success_radius_mm(0.1);
  o.environments = 1;
  o.make_environment = [](int) { return std::make_unique<gw::testing::PointMassTask>(); };
  o.action_low = gw::learner::VectorF::Constant(2, -1);
  o.action_high = gw::learner::VectorF::Constant(2, 1);
  o.run_dir = std::filesystem::path(gw::testing::MakeTempDir("point_mass"));
  o.stop_at_success_rate = 0.95;
  // Bounded by experience, not by the clock, so a slow machine gets the same chance: the run
  // stops at 95 % (after about 40 k env steps here) or gives up at 200 k; CTest's timeout is
  // only the backstop for a hang.
  o.max_env_steps = 200000;
  o.progress_period_s = 5;
  const gw::actor::LocalTrainingResult r = gw::actor::TrainLocally(o);
  std::cout << "point mass: " << r.training_env_steps << " env steps, " << r.updates << " updates, "
            << r.wall_s << " s\n";
  ASSERT_FALSE(r.rounds.empty());
  double best = 0;
  for (const auto& round : r.rounds) best = std::max(best, round.success_rate);
  EXPECT_GE(best, 0.95) << "after " << r.training_env_steps << " env steps, " << r.updates
                        << " updates";
  // The run directory holds what a user looks at.
  for (const char* f : {"metrics.csv", "evaluations.csv", "episodes.csv", "learning_curve.png",
                        "policy.onnx", "config.pbtxt"}) {
    EXPECT_TRUE(std::filesystem::exists(o.run_dir / f)) << f;
  }
  EXPECT_FALSE(gw::learner::ListCheckpoints(o.run_dir).empty());
}

}  // namespace
