// Adam (Kingma & Ba 2015) over one flat parameter vector, with bias correction.
// beta1 0.9, beta2 0.999, epsilon 1e-8: the paper's and PyTorch's defaults. The moments and the
// step count are state a checkpoint must carry for an exact resume.
#pragma once

#include <cstdint>

#include "learner/learning/mlp.h"

namespace gw::learner {

struct AdamState {
  VectorF first_moment;
  VectorF second_moment;
  int64_t steps = 0;
};

class Adam {
 public:
  Adam(int64_t parameter_count, double learning_rate);

  // parameters -= lr * m_hat / (sqrt(v_hat) + eps). Allocation-free.
  void Step(const VectorF& gradient, VectorF* parameters);

  double learning_rate() const { return learning_rate_; }
  void set_learning_rate(double lr) { learning_rate_ = lr; }
  const AdamState& state() const { return state_; }
  // Throws std::invalid_argument if the sizes do not match this optimiser.
  void set_state(const AdamState& state);

 private:
  double learning_rate_;
  AdamState state_;
  static constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEpsilon = 1e-8;
};

}  // namespace gw::learner
