// GoalReward: the sparse goal-reaching reward, the one definition the task (which ends an
// episode on success) and HER relabelling (which recomputes rewards for substituted goals)
// share, so a relabelled reward is exactly what the task would have paid.
// Success: Euclidean distance between achieved and desired goal < success_radius (the paper:
// tip within 15 mm of the target, in 3-D). Reward: step_reward every step, plus success_reward
// on the step that reaches the goal (the paper: -1, +1).
#pragma once

#include <Eigen/Core>

namespace gw::learner {

struct GoalReward {
  double success_radius = 15.0;
  double step_reward = -1.0;
  double success_reward = 1.0;

  template <typename A, typename B>
  bool Reached(const Eigen::MatrixBase<A>& achieved, const Eigen::MatrixBase<B>& goal) const {
    // Compared squared in float: the same arithmetic wherever it is evaluated.
    const float d2 = (achieved.template cast<float>() - goal.template cast<float>()).squaredNorm();
    const float r = static_cast<float>(success_radius);
    return d2 < r * r;
  }
  float Reward(bool reached) const {
    return static_cast<float>(step_reward + (reached ? success_reward : 0.0));
  }
};

}  // namespace gw::learner
