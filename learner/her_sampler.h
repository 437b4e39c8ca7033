// HerSampler: uniform transitions from the replay, with Hindsight Experience Replay goal
// relabelling (Andrychowicz et al., NeurIPS 2017).
//
// A transition (o_t, a_t, o_t+1) of a T-transition episode keeps its desired goal with
// probability 1 / (1 + k); otherwise ("future") the goal becomes the achieved goal of a step
// t' drawn uniformly from [t + 1, T] of the same episode, or ("final") that of step T. The
// reward and the terminal flag are recomputed from the achieved goal at t + 1 and the (new)
// goal by GoalReward, the task's own definition. A terminal transition (the goal reached) is
// not bootstrapped; running out of steps is a time limit, not a terminal (Pardo et al. 2018).
// Thread safety: a sampler holds no shared state; the buffer locks itself.
#pragma once

#include <random>

#include "idl/config/learner.pb.h"
#include "learner/goal_reward.h"
#include "learner/replay_buffer.h"

namespace gw::learner {

// A sampled batch, one transition per column; allocation-free once sized.
struct TransitionBatch {
  MatrixF observations, goal_inputs, actions, next_observations;
  MatrixF rewards, terminals;   // 1 x B; terminal = 1 when the goal was reached
  MatrixF next_achieved_goals;  // goal x B: what the reward was computed from
  MatrixF goals;                // goal x B: the (relabelled) goal in reward form
  void Resize(const EpisodeDims& dims, int batch);
  int size() const { return static_cast<int>(actions.cols()); }
};

class HerSampler {
 public:
  HerSampler(gw::config::HerConfig::Strategy strategy, int replay_k, GoalReward reward);

  // Fills `batch` (its current size). The buffer must hold >= 1 transition.
  void Sample(const ReplayBuffer& buffer, std::mt19937_64* rng, TransitionBatch* batch) const;

  double relabel_probability() const { return relabel_probability_; }
  const GoalReward& reward() const { return reward_; }

 private:
  gw::config::HerConfig::Strategy strategy_;
  double relabel_probability_;
  GoalReward reward_;
};

}  // namespace gw::learner
