// PolicySnapshot and Policy: the actor as the learner ships it (what gw::rl::v2::PolicyWeights
// carries) and its inference on the acting side.
//
// The actor maps [normalised observation; normalised goal input] to a tanh action in [-1, 1]^A;
// physical actions are action_low + (a + 1) / 2 * (action_high - action_low). Normalisation is
// the learner's RunningNormalizer: clip((x - mean) / std, -clip, clip), with std already floored
// by epsilon. Policy::Act() does not allocate (about 4 us at batch 1 for 3 x 256, see
// learner_bench).
#pragma once

#include <cstdint>

#include "learner/learning/mlp.h"

namespace gw::learner {

struct PolicySnapshot {
  int64_t version = 0;
  int64_t learner_updates = 0;
  MlpShape actor_shape;
  VectorF actor_parameters;
  VectorF observation_mean, observation_std;
  VectorF goal_mean, goal_std;
  float clip = 5;
  VectorF action_low, action_high;  // physical action limits, per component

  int observation_dim() const { return static_cast<int>(observation_mean.size()); }
  int goal_dim() const { return static_cast<int>(goal_mean.size()); }
};

// Empty if consistent (sizes, finite values, std > 0, low < high), else what is wrong.
std::string CheckSnapshot(const PolicySnapshot& snapshot);

class Policy {
 public:
  // Throws std::invalid_argument if CheckSnapshot() fails.
  explicit Policy(const PolicySnapshot& snapshot);

  const PolicySnapshot& snapshot() const { return snapshot_; }
  int64_t version() const { return snapshot_.version; }
  // The deterministic action in [-1, 1]^A for one observation and goal input.
  const VectorF& Act(const Eigen::Ref<const VectorF>& observation,
                     const Eigen::Ref<const VectorF>& goal_input);
  // [-1, 1] -> physical units.
  VectorF ToPhysical(const Eigen::Ref<const VectorF>& normalised_action) const;

 private:
  PolicySnapshot snapshot_;
  Mlp actor_;
  VectorF inv_observation_std_, inv_goal_std_;
  MatrixF input_;
  VectorF action_;
};

}  // namespace gw::learner
