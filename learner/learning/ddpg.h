// Ddpg: deep deterministic policy gradient (Lillicrap et al. 2016) for goal-conditioned
// inputs, as in the HER baseline (Andrychowicz et al. 2017):
//   critic: minimise mean (Q(o, g, a) - y)^2, y = clip(r + gamma (1 - terminal) Q'(o', g, mu'(o',
//   g)))
//           with y clipped to the returns the reward can produce ([step/(1-gamma), 0] for -1/0);
//   actor:  minimise -mean Q(o, g, mu(o, g)) + l2 * mean(mu(o, g)^2) (actions in [-1, 1]);
//   targets: theta' <- polyak theta' + (1 - polyak) theta every target_update_every_updates.
// Inputs are normalised by the running normalisers it owns; the caller updates their
// statistics (RunningNormalizer::Update) with the data it inserts.
// One thread: Update() is allocation-free after the first batch of a given size.
#pragma once

#include <cstdint>
#include <random>

#include "idl/config/learner.pb.h"
#include "learner/learning/adam.h"
#include "learner/learning/episode.h"
#include "learner/learning/goal_reward.h"
#include "learner/learning/her_sampler.h"
#include "learner/learning/normalizer.h"
#include "learner/learning/policy.h"

namespace gw::learner {

struct DdpgSettings {
  std::vector<int> actor_hidden{256, 256, 256}, critic_hidden{256, 256, 256};
  double actor_learning_rate = 1e-3, critic_learning_rate = 1e-3;
  double gamma = 0.98;
  double polyak = 0.95;
  int target_update_every_updates = 40;
  double action_l2_penalty = 1.0;
  double learning_rate_decay_per_update = 1.0;
  double normalizer_clip = 5.0, normalizer_epsilon = 0.01;
  GoalReward reward;  // for the return bounds the targets are clipped to

  // From a learner config; gamma 0 resolves to 1 - 1 / max_episode_steps.
  static DdpgSettings FromConfig(const gw::config::LearnerConfig& config);
};

struct UpdateStats {
  double critic_loss = 0;
  double actor_loss = 0;
  double q_mean = 0;
  double target_mean = 0;
};

class Ddpg {
 public:
  Ddpg(const DdpgSettings& settings, const EpisodeDims& dims, uint64_t seed);

  UpdateStats Update(const TransitionBatch& batch);
  int64_t updates() const { return updates_; }
  void set_updates(int64_t updates) { updates_ = updates; }

  // The actor and normaliser statistics as a policy; action limits in physical units.
  PolicySnapshot Snapshot(int64_t version, const VectorF& action_low,
                          const VectorF& action_high) const;

  // The critic's Q(o, g, a) for a batch (tests, diagnostics). Inputs are not normalised.
  MatrixF EvaluateQ(const MatrixF& observations, const MatrixF& goal_inputs,
                    const MatrixF& actions);

  const DdpgSettings& settings() const { return settings_; }
  const EpisodeDims& dims() const { return dims_; }
  Mlp& actor() { return actor_; }
  Mlp& critic() { return critic_; }
  Mlp& actor_target() { return actor_target_; }
  Mlp& critic_target() { return critic_target_; }
  Adam& actor_optimizer() { return actor_adam_; }
  Adam& critic_optimizer() { return critic_adam_; }
  RunningNormalizer& observation_normalizer() { return observation_normalizer_; }
  RunningNormalizer& goal_normalizer() { return goal_normalizer_; }
  const RunningNormalizer& observation_normalizer() const { return observation_normalizer_; }
  const RunningNormalizer& goal_normalizer() const { return goal_normalizer_; }

 private:
  void Resize(int batch);

  DdpgSettings settings_;
  EpisodeDims dims_;
  std::mt19937_64 init_rng_;
  Mlp actor_, critic_, actor_target_, critic_target_;
  Adam actor_adam_, critic_adam_;
  RunningNormalizer observation_normalizer_, goal_normalizer_;
  double return_low_, return_high_;
  int64_t updates_ = 0;
  // Scratch, sized per batch.
  MatrixF actor_in_, actor_in_next_, critic_in_, critic_in_next_, target_q_, dq_, dcritic_in_,
      daction_;
  VectorF actor_grad_, critic_grad_;
};

}  // namespace gw::learner
