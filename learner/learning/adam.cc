#include "learner/learning/adam.h"

#include <cmath>
#include <stdexcept>

namespace gw::learner {

Adam::Adam(int64_t parameter_count, double learning_rate) : learning_rate_(learning_rate) {
  state_.first_moment = VectorF::Zero(parameter_count);
  state_.second_moment = VectorF::Zero(parameter_count);
}

void Adam::Step(const VectorF& gradient, VectorF* parameters) {
  if (gradient.size() != state_.first_moment.size() ||
      parameters->size() != state_.first_moment.size()) {
    throw std::invalid_argument("Adam::Step: gradient/parameter size does not match");
  }
  ++state_.steps;
  const float b1 = static_cast<float>(kBeta1), b2 = static_cast<float>(kBeta2);
  state_.first_moment = b1 * state_.first_moment + (1.0f - b1) * gradient;
  state_.second_moment = b2 * state_.second_moment + (1.0f - b2) * gradient.cwiseAbs2();
  const double t = static_cast<double>(state_.steps);
  const float step = static_cast<float>(learning_rate_ / (1.0 - std::pow(kBeta1, t)));
  const float v_scale = static_cast<float>(1.0 / (1.0 - std::pow(kBeta2, t)));
  parameters->array() -=
      step * state_.first_moment.array() /
      ((state_.second_moment.array() * v_scale).sqrt() + static_cast<float>(kEpsilon));
}

void Adam::set_state(const AdamState& state) {
  if (state.first_moment.size() != state_.first_moment.size() ||
      state.second_moment.size() != state_.second_moment.size() || state.steps < 0) {
    throw std::invalid_argument("Adam state does not match the network (size " +
                                std::to_string(state_.first_moment.size()) + ")");
  }
  state_ = state;
}

}  // namespace gw::learner
