// PointMassTask: a 2-D goal-reaching toy with a sparse reward, for tests of the whole learning
// stack (the HER paper's sanity problem in miniature). A point in [-1, 1]^2 moves by
// step_size * action per step; goals are uniform in the square; success within
// success_radius. Observation = position, goal input = goal = target position.
#pragma once

#include "actor_worker/task/goal_environment.h"

namespace gw::testing {

class PointMassTask : public gw::actor::GoalEnvironment {
 public:
  explicit PointMassTask(int max_steps = 50, double step_size = 0.1, double success_radius = 0.1);

  gw::learner::EpisodeDims dims() const override { return {2, 2, 2, 2}; }
  gw::learner::GoalReward reward() const override { return reward_; }
  int max_episode_steps() const override { return max_steps_; }
  gw::actor::GoalStep Reset(std::mt19937_64* rng) override;
  gw::actor::GoalStep Step(const gw::learner::VectorF& action) override;
  const gw::learner::VectorF& goal_input() const override { return goal_; }
  const gw::learner::VectorF& goal() const override { return goal_; }
  gw::learner::EpisodeOutcome outcome() const override { return outcome_; }
  std::string goal_label() const override { return goal_[0] < 0 ? "left" : "right"; }

 private:
  gw::actor::GoalStep Current(bool reached);

  int max_steps_;
  double step_size_;
  gw::learner::GoalReward reward_;
  gw::learner::VectorF position_, goal_;
  int steps_ = 0;
  gw::learner::EpisodeOutcome outcome_ = gw::learner::EpisodeOutcome::kTimeout;
};

}  // namespace gw::testing
