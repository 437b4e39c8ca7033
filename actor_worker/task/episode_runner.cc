#include "actor_worker/task/episode_runner.h"

#include <algorithm>

#include "learner/learning/uniform01.h"

namespace gw::actor {

using gw::learner::Uniform01;

gw::learner::Episode RunEpisode(GoalEnvironment* env, gw::learner::Policy* policy,
                                const Exploration& exploration, bool evaluation,
                                std::mt19937_64* rng, EpisodeSummary* summary,
                                const std::atomic<bool>* abort) {
  const GoalStep first = env->Reset(rng);
  return ContinueEpisode(env, first, policy, exploration, evaluation, rng, summary, abort);
}

gw::learner::Episode ContinueEpisode(GoalEnvironment* env, GoalStep step,
                                     gw::learner::Policy* policy, const Exploration& exploration,
                                     bool evaluation, std::mt19937_64* rng, EpisodeSummary* summary,
                                     const std::atomic<bool>* abort) {
  const gw::learner::EpisodeDims d = env->dims();
  const int max_steps = env->max_episode_steps();
  gw::learner::Episode e;
  e.observations.resize(d.observation, max_steps + 1);
  e.achieved_goal_inputs.resize(d.goal_input, max_steps + 1);
  e.achieved_goals.resize(d.goal, max_steps + 1);
  e.actions.resize(d.action, max_steps);
  e.goal_input = env->goal_input();
  e.goal = env->goal();
  e.evaluation = evaluation;
  e.policy_version = policy != nullptr ? policy->version() : -1;
  e.target_label = env->goal_label();

  std::normal_distribution<float> noise(0.0f, 1.0f);
  const double scale = evaluation ? 0.0 : exploration.noise_scale;
  gw::learner::VectorF action(d.action);
  EpisodeSummary s;
  float last_rotation = 0;
  int t = 0;
  for (;;) {
    e.observations.col(t) = *step.observation;
    e.achieved_goal_inputs.col(t) = *step.achieved_goal_input;
    e.achieved_goals.col(t) = *step.achieved_goal;
    if (step.done || t == max_steps) break;
    if (abort != nullptr && abort->load(std::memory_order_relaxed)) {
      s.aborted = true;
      break;
    }
    const bool random =
        policy == nullptr || (!evaluation && policy->version() == 0) ||
        (scale > 0 && Uniform01(rng) < exploration.random_action_probability * scale);
    if (random) {
      for (int k = 0; k < d.action; ++k) action[k] = static_cast<float>(2 * Uniform01(rng) - 1);
    } else {
      action = policy->Act(*step.observation, env->goal_input());
      if (scale > 0) {
        for (int k = 0; k < d.action; ++k) {
          action[k] += static_cast<float>(exploration.noise_sigma * scale) * noise(*rng);
        }
      }
      action = action.cwiseMax(-1.0f).cwiseMin(1.0f);
    }
    if (action[0] != 0 && last_rotation != 0 && (action[0] > 0) != (last_rotation > 0)) {
      ++s.rotation_sign_changes;
    }
    if (action[0] != 0) last_rotation = action[0];
    e.actions.col(t) = action;
    step = env->Step(action);
    ++t;
  }
  e.observations.conservativeResize(Eigen::NoChange, t + 1);
  e.achieved_goal_inputs.conservativeResize(Eigen::NoChange, t + 1);
  e.achieved_goals.conservativeResize(Eigen::NoChange, t + 1);
  e.actions.conservativeResize(Eigen::NoChange, t);
  e.outcome = env->outcome();
  s.steps = t;
  s.success = e.outcome == gw::learner::EpisodeOutcome::kSuccess;
  s.outcome = e.outcome;
  if (summary != nullptr) *summary = s;
  return e;
}

}  // namespace gw::actor
