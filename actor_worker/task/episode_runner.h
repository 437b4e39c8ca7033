// RunEpisode: one episode of a GoalEnvironment under a policy, recorded as a learner Episode.
//
// Exploration (training episodes; the HER baseline's scheme): with probability
// random_action_probability a uniformly random action in [-1, 1]^A, otherwise the policy's
// action plus Gaussian noise of sigma = noise_sigma_fraction (of the half-range, i.e. of the
// largest action), clipped to [-1, 1]. Evaluation episodes use the policy's action as it is.
// Without a policy (before the first weights), and under the untrained version-0 policy the
// learner publishes at start, every training action is random: the warm-up data is as varied as
// uniform actions make it (the HER baseline's random warm-up), not the near-constant output of
// an untrained network.
#pragma once

#include <atomic>
#include <random>

#include "actor_worker/task/goal_environment.h"
#include "learner/learning/policy.h"

namespace gw::actor {

struct Exploration {
  double noise_sigma = 0.2;
  double random_action_probability = 0.3;
  double noise_scale = 1.0;  // ActorControl's noise scale; 0 turns both off
};

struct EpisodeSummary {
  int steps = 0;
  bool success = false;
  gw::learner::EpisodeOutcome outcome = gw::learner::EpisodeOutcome::kTimeout;
  // How often the rotation command changed sign, per second of the episode (the paper's
  // "wiggle"); needs the control period.
  int rotation_sign_changes = 0;
  bool aborted = false;  // ended early because *abort was set; not an episode to use
};

// Runs to the end of the episode, or until *abort becomes true (checked every step; a process
// stopping mid-episode). `policy` may be null (random actions). Throws what the environment
// throws (EnvironmentError).
gw::learner::Episode RunEpisode(GoalEnvironment* env, gw::learner::Policy* policy,
                                const Exploration& exploration, bool evaluation,
                                std::mt19937_64* rng, EpisodeSummary* summary,
                                const std::atomic<bool>* abort = nullptr);

// The same from a prepared first step (after a Reset the caller made, e.g. with a chosen goal).
gw::learner::Episode ContinueEpisode(GoalEnvironment* env, GoalStep first,
                                     gw::learner::Policy* policy, const Exploration& exploration,
                                     bool evaluation, std::mt19937_64* rng, EpisodeSummary* summary,
                                     const std::atomic<bool>* abort = nullptr);

}  // namespace gw::actor
