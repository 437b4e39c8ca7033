// HerSampler: uniform transitions from the replay, with Hindsight Experience Replay goal
// relabelling (Andrychowicz et al., NeurIPS 2017).
//
// A transition (o_t, a_t, o_t+1) of a T-transition episode keeps its desired goal with
// probability 1 / (1 + k); otherwise ("future") the goal becomes the achieved goal of a step
// t' drawn uniformly from [t + 1, T] of the same episode, or ("final") that of step T. The
// rewards are recomputed from the achieved goals and the (new) goal by GoalReward, the task's
// own definition.
//
// n-step returns (n = return_steps): the batch holds R = sum_k gamma^k r_(t+k) over the steps
// t .. t+m-1, where m <= n stops early at the step that reaches the goal or at the episode's
// end, and o' = o_(t+m) with the discount gamma^m for the bootstrap. The m - 1 later actions
// are the behaviour policy's (the small off-policy bias D4PG and Ape-X DDPG accept for much
// faster propagation of the sparse reward). A terminal transition (the goal reached) is not
// bootstrapped (discount 0); running out of steps is a time limit, not a terminal (Pardo et
// al. 2018). n = 1 is the plain one-step target.
// Thread safety: a sampler holds no shared state; the buffer locks itself.
#pragma once

#include <random>

#include "idl/config/learner.pb.h"
#include "learner/learning/goal_reward.h"
#include "learner/learning/replay_buffer.h"

namespace gw::learner {

// A sampled batch, one transition per column; allocation-free once sized.
struct TransitionBatch {
  MatrixF observations, goal_inputs, actions, next_observations;
  MatrixF rewards;              // 1 x B: discounted sum of the rewards up to o'
  MatrixF terminals;            // 1 x B: 1 when the goal was reached (at o')
  MatrixF discounts;            // 1 x B: gamma^m of the bootstrap at o', 0 when terminal
  MatrixF next_achieved_goals;  // goal x B: at o', what the last reward was computed from
  MatrixF goals;                // goal x B: the (relabelled) goal in reward form
  void Resize(const EpisodeDims& dims, int batch);
  int size() const { return static_cast<int>(actions.cols()); }
};

class HerSampler {
 public:
  HerSampler(gw::config::HerConfig::Strategy strategy, int replay_k, GoalReward reward,
             int return_steps, double gamma);

  // Fills `batch` (its current size). The buffer must hold >= 1 transition.
  void Sample(const ReplayBuffer& buffer, std::mt19937_64* rng, TransitionBatch* batch) const;

  double relabel_probability() const { return relabel_probability_; }
  const GoalReward& reward() const { return reward_; }
  int return_steps() const { return return_steps_; }

 private:
  gw::config::HerConfig::Strategy strategy_;
  double relabel_probability_;
  GoalReward reward_;
  int return_steps_;
  float gamma_;
};

}  // namespace gw::learner
