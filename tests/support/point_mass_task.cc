#include "tests/support/point_mass_task.h"

namespace gw::testing {

PointMassTask::PointMassTask(int max_steps, double step_size, double success_radius)
    : max_steps_(max_steps),
      step_size_(step_size),
      reward_{success_radius, -1.0, 1.0},
      position_(gw::learner::VectorF::Zero(2)),
      goal_(gw::learner::VectorF::Zero(2)) {}

gw::actor::GoalStep PointMassTask::Reset(std::mt19937_64* rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  position_ << u(*rng), u(*rng);
  goal_ << u(*rng), u(*rng);
  steps_ = 0;
  outcome_ = gw::learner::EpisodeOutcome::kTimeout;
  return Current(false);
}

gw::actor::GoalStep PointMassTask::Step(const gw::learner::VectorF& action) {
  position_ = (position_ + static_cast<float>(step_size_) * action.cwiseMax(-1.0f).cwiseMin(1.0f))
                  .cwiseMax(-1.0f)
                  .cwiseMin(1.0f);
  ++steps_;
  return Current(reward_.Reached(position_, goal_));
}

gw::actor::GoalStep PointMassTask::Current(bool reached) {
  const bool done = reached || steps_ >= max_steps_;
  if (reached) outcome_ = gw::learner::EpisodeOutcome::kSuccess;
  return {&position_, &position_, &position_, reached, done};
}

}  // namespace gw::testing
