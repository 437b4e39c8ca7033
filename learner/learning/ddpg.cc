#include "learner/learning/ddpg.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gw::learner {
namespace {

MlpShape ActorShape(const DdpgSettings& s, const EpisodeDims& d) {
  return {d.observation + d.goal_input, s.actor_hidden, d.action, OutputActivation::kTanh};
}

MlpShape CriticShape(const DdpgSettings& s, const EpisodeDims& d) {
  return {d.observation + d.goal_input + d.action, s.critic_hidden, 1, OutputActivation::kLinear};
}

void PolyakAverage(double polyak, const Mlp& online, Mlp* target) {
  const float p = static_cast<float>(polyak);
  target->parameters() = p * target->parameters() + (1.0f - p) * online.parameters();
}

}  // namespace

DdpgSettings DdpgSettings::FromConfig(const gw::config::LearnerConfig& c) {
  DdpgSettings s;
  s.actor_hidden.assign(c.actor().hidden_units().begin(), c.actor().hidden_units().end());
  s.critic_hidden.assign(c.critic().hidden_units().begin(), c.critic().hidden_units().end());
  s.actor_learning_rate = c.ddpg().actor_learning_rate();
  s.critic_learning_rate = c.ddpg().critic_learning_rate();
  s.gamma = c.ddpg().gamma() > 0 ? c.ddpg().gamma() : 1.0 - 1.0 / c.task().max_episode_steps();
  s.polyak = c.ddpg().polyak();
  s.target_update_every_updates = std::max(1, c.ddpg().target_update_every_updates());
  s.action_l2_penalty = c.ddpg().action_l2_penalty();
  s.learning_rate_decay_per_update = c.ddpg().learning_rate_decay_per_update();
  s.normalizer_clip = c.normalizer().clip();
  s.normalizer_epsilon = c.normalizer().epsilon();
  s.reward = {c.task().success_radius_mm(), c.task().step_reward(), c.task().success_reward()};
  return s;
}

Ddpg::Ddpg(const DdpgSettings& s, const EpisodeDims& d, uint64_t seed)
    : settings_(s),
      dims_(d),
      init_rng_(seed),
      actor_(ActorShape(s, d), &init_rng_),
      critic_(CriticShape(s, d), &init_rng_),
      actor_target_(actor_),
      critic_target_(critic_),
      actor_adam_(actor_.parameters().size(), s.actor_learning_rate),
      critic_adam_(critic_.parameters().size(), s.critic_learning_rate),
      observation_normalizer_(d.observation, s.normalizer_clip, s.normalizer_epsilon),
      goal_normalizer_(d.goal_input, s.normalizer_clip, s.normalizer_epsilon) {
  if (!(s.gamma >= 0 && s.gamma < 1)) throw std::invalid_argument("gamma must be in [0, 1)");
  // Every return the reward can produce lies in [low, high]: a per-step reward in
  // [step, step + success], discounted over an unbounded horizon.
  const double lo =
      std::min({s.reward.step_reward, s.reward.step_reward + s.reward.success_reward, 0.0});
  const double hi =
      std::max({s.reward.step_reward, s.reward.step_reward + s.reward.success_reward, 0.0});
  return_low_ = lo / (1.0 - s.gamma);
  return_high_ = hi / (1.0 - s.gamma);
}

void Ddpg::Resize(int b) {
  const int og = dims_.observation + dims_.goal_input;
  actor_in_.resize(og, b);
  actor_in_next_.resize(og, b);
  critic_in_.resize(og + dims_.action, b);
  critic_in_next_.resize(og + dims_.action, b);
  target_q_.resize(1, b);
  dq_.resize(1, b);
  daction_.resize(dims_.action, b);
}

UpdateStats Ddpg::Update(const TransitionBatch& batch) {
  const int b = batch.size();
  const int o = dims_.observation, g = dims_.goal_input, a = dims_.action;
  if (b < 1 || batch.observations.rows() != o || batch.goal_inputs.rows() != g ||
      batch.actions.rows() != a || batch.discounts.cols() != b) {
    throw std::invalid_argument("Ddpg::Update: batch does not match the task dimensions");
  }
  if (actor_in_.cols() != b) Resize(b);
  UpdateStats stats;

  // Normalised inputs: [o; g] for the actor, [o; g; a] for the critic.
  observation_normalizer_.Normalize(batch.observations, actor_in_.topRows(o));
  goal_normalizer_.Normalize(batch.goal_inputs, actor_in_.bottomRows(g));
  observation_normalizer_.Normalize(batch.next_observations, actor_in_next_.topRows(o));
  actor_in_next_.bottomRows(g) = actor_in_.bottomRows(g);

  // Bootstrapped, clipped targets from the target networks.
  critic_in_next_.topRows(o + g) = actor_in_next_;
  critic_in_next_.bottomRows(a) = actor_target_.Forward(actor_in_next_);
  const MatrixF& next_q = critic_target_.Forward(critic_in_next_);
  // The sampler's discount is gamma^m of an m-step return, 0 where the goal was reached.
  const float low = static_cast<float>(return_low_), high = static_cast<float>(return_high_);
  for (int i = 0; i < b; ++i) {
    const float y = batch.rewards(0, i) + batch.discounts(0, i) * next_q(0, i);
    target_q_(0, i) = std::clamp(y, low, high);
  }
  stats.target_mean = target_q_.mean();

  // Critic step.
  critic_in_.topRows(o + g) = actor_in_;
  critic_in_.bottomRows(a) = batch.actions;
  const MatrixF& q = critic_.Forward(critic_in_);
  dq_ = (q - target_q_) * (2.0f / b);
  stats.critic_loss = (q - target_q_).squaredNorm() / b;
  stats.q_mean = q.mean();
  critic_.Backward(dq_, &critic_grad_, nullptr);
  critic_adam_.Step(critic_grad_, &critic_.parameters());

  // Actor step through the (updated) critic.
  const MatrixF& pi = actor_.Forward(actor_in_);
  critic_in_.bottomRows(a) = pi;
  const MatrixF& q_pi = critic_.Forward(critic_in_);
  const float l2 = static_cast<float>(settings_.action_l2_penalty);
  stats.actor_loss = -q_pi.mean() + l2 * pi.squaredNorm() / (static_cast<double>(b) * a);
  dq_.setConstant(-1.0f / b);
  critic_.Backward(dq_, nullptr, &dcritic_in_);
  daction_ = dcritic_in_.bottomRows(a) + pi * (2.0f * l2 / (static_cast<float>(b) * a));
  actor_.Backward(daction_, &actor_grad_, nullptr);
  actor_adam_.Step(actor_grad_, &actor_.parameters());

  ++updates_;
  if (updates_ % settings_.target_update_every_updates == 0) {
    PolyakAverage(settings_.polyak, actor_, &actor_target_);
    PolyakAverage(settings_.polyak, critic_, &critic_target_);
  }
  if (settings_.learning_rate_decay_per_update < 1.0) {
    const double decay = settings_.learning_rate_decay_per_update;
    actor_adam_.set_learning_rate(actor_adam_.learning_rate() * decay);
    critic_adam_.set_learning_rate(critic_adam_.learning_rate() * decay);
  }
  return stats;
}

PolicySnapshot Ddpg::Snapshot(int64_t version, const VectorF& action_low,
                              const VectorF& action_high) const {
  PolicySnapshot s;
  s.version = version;
  s.learner_updates = updates_;
  s.actor_shape = actor_.shape();
  s.actor_parameters = actor_.parameters();
  s.observation_mean = observation_normalizer_.mean();
  s.observation_std = observation_normalizer_.std();
  s.goal_mean = goal_normalizer_.mean();
  s.goal_std = goal_normalizer_.std();
  s.clip = static_cast<float>(settings_.normalizer_clip);
  s.action_low = action_low;
  s.action_high = action_high;
  return s;
}

MatrixF Ddpg::EvaluateQ(const MatrixF& observations, const MatrixF& goal_inputs,
                        const MatrixF& actions) {
  const int o = dims_.observation, g = dims_.goal_input;
  MatrixF in(o + g + dims_.action, observations.cols());
  observation_normalizer_.Normalize(observations, in.topRows(o));
  goal_normalizer_.Normalize(goal_inputs, in.middleRows(o, g));
  in.bottomRows(dims_.action) = actions;
  return critic_.Forward(in);
}

}  // namespace gw::learner
