#include "learner/learning/mlp.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "learner/learning/uniform01.h"

namespace gw::learner {

std::vector<int> MlpShape::Widths() const {
  std::vector<int> w{input_dim};
  w.insert(w.end(), hidden_units.begin(), hidden_units.end());
  w.push_back(output_dim);
  return w;
}

int64_t MlpShape::ParameterCount() const {
  const std::vector<int> w = Widths();
  int64_t n = 0;
  for (size_t l = 0; l + 1 < w.size(); ++l) n += int64_t{w[l + 1]} * (w[l] + 1);
  return n;
}

Mlp::Mlp(const MlpShape& shape, std::mt19937_64* rng) : shape_(shape) {
  const std::vector<int> w = shape_.Widths();
  for (int width : w) {
    if (width <= 0) throw std::invalid_argument("Mlp: every layer width must be > 0");
  }
  parameters_ = VectorF::Zero(shape_.ParameterCount());
  int64_t offset = 0;
  for (size_t l = 0; l + 1 < w.size(); ++l) {
    weight_offset_.push_back(offset);
    offset += int64_t{w[l + 1]} * w[l];
    bias_offset_.push_back(offset);
    offset += w[l + 1];
  }
  BindMaps();
  // Glorot-uniform: U(-a, a), a = sqrt(6 / (fan_in + fan_out)). Drawn from the raw engine
  // output so the same seed gives the same network with any standard library.
  for (size_t l = 0; l < weights_.size(); ++l) {
    const double a = std::sqrt(6.0 / (w[l] + w[l + 1]));
    for (Eigen::Index i = 0; i < weights_[l].size(); ++i) {
      const double u = Uniform01(rng);
      weights_[l].data()[i] = static_cast<float>((2 * u - 1) * a);
    }
  }
}

Mlp::Mlp(const Mlp& other)
    : shape_(other.shape_),
      parameters_(other.parameters_),
      weight_offset_(other.weight_offset_),
      bias_offset_(other.bias_offset_) {
  BindMaps();
}

Mlp& Mlp::operator=(const Mlp& other) {
  if (this == &other) return *this;
  shape_ = other.shape_;
  parameters_ = other.parameters_;
  weight_offset_ = other.weight_offset_;
  bias_offset_ = other.bias_offset_;
  BindMaps();
  return *this;
}

void Mlp::BindMaps() {
  const std::vector<int> w = shape_.Widths();
  weights_.clear();
  biases_.clear();
  for (size_t l = 0; l + 1 < w.size(); ++l) {
    weights_.emplace_back(parameters_.data() + weight_offset_[l], w[l + 1], w[l]);
    biases_.emplace_back(parameters_.data() + bias_offset_[l], w[l + 1]);
  }
  activations_.assign(w.size(), MatrixF());
  deltas_.assign(weights_.size(), MatrixF());
}

Eigen::Map<const MatrixF> Mlp::weight(int layer) const {
  return {weights_.at(layer).data(), weights_[layer].rows(), weights_[layer].cols()};
}

Eigen::Map<const VectorF> Mlp::bias(int layer) const {
  return {biases_.at(layer).data(), biases_[layer].size()};
}

const MatrixF& Mlp::Forward(const Eigen::Ref<const MatrixF>& x) {
  if (x.rows() != shape_.input_dim) {
    throw std::invalid_argument("Mlp::Forward: input has " + std::to_string(x.rows()) +
                                " rows, the network takes " + std::to_string(shape_.input_dim));
  }
  activations_[0] = x;
  const int layers = layer_count();
  for (int l = 0; l < layers; ++l) {
    MatrixF& out = activations_[l + 1];
    out.noalias() = weights_[l] * activations_[l];
    out.colwise() += biases_[l];
    if (l + 1 < layers) {
      out = out.cwiseMax(0.0f);
    } else if (shape_.output == OutputActivation::kTanh) {
      out = out.array().tanh().matrix();
    }
  }
  return activations_.back();
}

void Mlp::Backward(const Eigen::Ref<const MatrixF>& dy, VectorF* grad, MatrixF* dx) {
  const int layers = layer_count();
  const MatrixF& y = activations_.back();
  if (dy.rows() != y.rows() || dy.cols() != y.cols()) {
    throw std::invalid_argument("Mlp::Backward: dy does not match the last Forward() output");
  }
  if (grad != nullptr && grad->size() != parameters_.size()) grad->resize(parameters_.size());
  MatrixF& top = deltas_[layers - 1];
  if (shape_.output == OutputActivation::kTanh) {
    top = dy.cwiseProduct((1.0f - y.array().square()).matrix());
  } else {
    top = dy;
  }
  for (int l = layers - 1; l >= 0; --l) {
    const MatrixF& delta = deltas_[l];
    if (grad != nullptr) {
      Eigen::Map<MatrixF> dW(grad->data() + weight_offset_[l], weights_[l].rows(),
                             weights_[l].cols());
      Eigen::Map<VectorF> db(grad->data() + bias_offset_[l], biases_[l].size());
      dW.noalias() = delta * activations_[l].transpose();
      db = delta.rowwise().sum();
    }
    if (l > 0) {
      MatrixF& below = deltas_[l - 1];
      below.noalias() = weights_[l].transpose() * delta;
      // ReLU': the unit was active iff its output is > 0.
      below = (activations_[l].array() > 0.0f).select(below, 0.0f);
    } else if (dx != nullptr) {
      dx->noalias() = weights_[0].transpose() * delta;
    }
  }
}

}  // namespace gw::learner
