// GoalEnvironment: a goal-conditioned episodic task as the episode runner drives it, with
// actions normalised to [-1, 1]^A. The navigation task (navigation_task.h) implements it over a
// wire backend; the tests implement it for toy problems so the same runner, learner and trainer
// are exercised end to end on something that learns in seconds.
//
// Contract: Reset() starts an episode and fills the first step; Step() applies one action and
// returns whether the episode ended; after the end, outcome() classifies it. The achieved goal
// of every step and the desired goal come in both forms (episode.h): as the networks see them
// and as the reward is computed; `reward()` is the task's own GoalReward, the one HER uses.
#pragma once

#include <random>
#include <string>

#include "learner/learning/episode.h"
#include "learner/learning/goal_reward.h"

namespace gw::actor {

struct GoalStep {
  const gw::learner::VectorF* observation = nullptr;
  const gw::learner::VectorF* achieved_goal_input = nullptr;
  const gw::learner::VectorF* achieved_goal = nullptr;
  bool reached = false;  // the goal is reached (success, the episode ends)
  bool done = false;     // the episode ended (success or out of steps)
};

class GoalEnvironment {
 public:
  virtual ~GoalEnvironment() = default;
  virtual gw::learner::EpisodeDims dims() const = 0;
  virtual gw::learner::GoalReward reward() const = 0;
  virtual int max_episode_steps() const = 0;

  // New episode with a goal drawn from rng; the returned step is step 0.
  virtual GoalStep Reset(std::mt19937_64* rng) = 0;
  virtual GoalStep Step(const gw::learner::VectorF& action) = 0;

  virtual const gw::learner::VectorF& goal_input() const = 0;
  virtual const gw::learner::VectorF& goal() const = 0;
  // Valid once done: success, wrong branch, entanglement or timeout.
  virtual gw::learner::EpisodeOutcome outcome() const = 0;
  // A label of the current goal for per-class reports (the target's branch).
  virtual std::string goal_label() const = 0;
};

}  // namespace gw::actor
