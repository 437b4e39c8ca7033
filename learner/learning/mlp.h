// Mlp: a fully connected network in float32 on Eigen, batched (one sample per column).
//
// Layers: hidden ReLU layers, then a linear or tanh output. All parameters live in one flat
// vector (layer by layer: W row-major-free Eigen column-major block, then b), so Adam, Polyak
// averaging, checkpoints and weight messages work on a single contiguous array; the layers are
// Eigen::Maps into it. Initialisation: Glorot-uniform weights, zero biases (Glorot & Bengio
// 2010, what PyTorch/TF DDPG baselines use for tanh/ReLU MLPs of this size).
//
// Forward() keeps the activations for one Backward(). Neither allocates once a batch size has
// been seen (buffers are sized on the first call with that batch size). Not thread-safe: one
// Mlp per thread; copy it (or its parameters) to share.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace gw::learner {

using MatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;
using VectorF = Eigen::VectorXf;

enum class OutputActivation { kLinear, kTanh };

struct MlpShape {
  int input_dim = 0;
  std::vector<int> hidden_units;
  int output_dim = 0;
  OutputActivation output = OutputActivation::kLinear;

  // Layer widths from input to output: input, hidden..., output.
  std::vector<int> Widths() const;
  int64_t ParameterCount() const;
  bool operator==(const MlpShape&) const = default;
};

class Mlp {
 public:
  Mlp(const MlpShape& shape, std::mt19937_64* rng);
  Mlp(const Mlp& other);
  Mlp& operator=(const Mlp& other);

  const MlpShape& shape() const { return shape_; }
  int input_dim() const { return shape_.input_dim; }
  int output_dim() const { return shape_.output_dim; }
  int layer_count() const { return static_cast<int>(weights_.size()); }

  VectorF& parameters() { return parameters_; }
  const VectorF& parameters() const { return parameters_; }
  // Layer l: y = W x + b, W is (out x in).
  Eigen::Map<const MatrixF> weight(int layer) const;
  Eigen::Map<const VectorF> bias(int layer) const;

  // y = f(x) for a batch x (input_dim x B). The reference stays valid until the next call.
  const MatrixF& Forward(const Eigen::Ref<const MatrixF>& x);
  // Gradients of a loss with dL/dy = dy (output_dim x B) for the last Forward(): writes
  // dL/dparameters into `grad` (same layout as parameters()) unless it is null, and dL/dx into
  // `dx` unless it is null. At least one of them must be wanted.
  void Backward(const Eigen::Ref<const MatrixF>& dy, VectorF* grad, MatrixF* dx);

 private:
  void BindMaps();

  MlpShape shape_;
  VectorF parameters_;
  // Offsets of each layer's W and b inside parameters_.
  std::vector<int64_t> weight_offset_, bias_offset_;
  std::vector<Eigen::Map<MatrixF>> weights_;
  std::vector<Eigen::Map<VectorF>> biases_;
  // activations_[0] = input, activations_[l + 1] = output of layer l.
  std::vector<MatrixF> activations_;
  std::vector<MatrixF> deltas_;  // dL/dz of each layer
};

}  // namespace gw::learner
