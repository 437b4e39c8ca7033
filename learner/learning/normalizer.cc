#include "learner/learning/normalizer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gw::learner {

RunningNormalizer::RunningNormalizer(int dim, double clip, double epsilon)
    : clip_(clip), epsilon_(epsilon) {
  if (dim <= 0 || !(clip > 0) || !(epsilon > 0)) {
    throw std::invalid_argument("RunningNormalizer needs dim > 0, clip > 0 and epsilon > 0");
  }
  stats_.sum = Eigen::VectorXd::Zero(dim);
  stats_.sum_squares = Eigen::VectorXd::Zero(dim);
  mean_ = VectorF::Zero(dim);
  std_ = VectorF::Ones(dim);
  inv_std_ = VectorF::Ones(dim);
  Recompute();
}

void RunningNormalizer::Update(const Eigen::Ref<const MatrixF>& samples) {
  if (samples.rows() != dim()) {
    throw std::invalid_argument("RunningNormalizer::Update: samples have " +
                                std::to_string(samples.rows()) + " rows, expected " +
                                std::to_string(dim()));
  }
  const Eigen::MatrixXd s = samples.cast<double>();
  stats_.sum += s.rowwise().sum();
  stats_.sum_squares += s.array().square().matrix().rowwise().sum();
  stats_.count += static_cast<double>(samples.cols());
  Recompute();
}

void RunningNormalizer::Recompute() {
  // No statistics yet: the identity, as the HER baseline starts. The epsilon floor of an empty
  // count divided every input by epsilon instead, so the untrained policy published before any
  // data saw nearly every input clipped at +-clip.
  if (stats_.count <= 0) {
    mean_.setZero();
    std_.setOnes();
    inv_std_.setOnes();
    return;
  }
  const double n = stats_.count;
  for (int i = 0; i < dim(); ++i) {
    const double mean = stats_.sum[i] / n;
    const double var = std::max(stats_.sum_squares[i] / n - mean * mean, 0.0);
    const double sd = std::max(std::sqrt(var), epsilon_);
    mean_[i] = static_cast<float>(mean);
    std_[i] = static_cast<float>(sd);
    inv_std_[i] = 1.0f / std_[i];  // as Policy computes it: the same float arithmetic
  }
}

void RunningNormalizer::Normalize(const Eigen::Ref<const MatrixF>& x,
                                  Eigen::Ref<MatrixF> out) const {
  const float c = static_cast<float>(clip_);
  out = ((x.colwise() - mean_).array().colwise() * inv_std_.array()).cwiseMax(-c).cwiseMin(c);
}

void RunningNormalizer::set_stats(const NormalizerStats& stats) {
  if (stats.sum.size() != dim() || stats.sum_squares.size() != dim() || stats.count < 0) {
    throw std::invalid_argument("normaliser statistics have dimension " +
                                std::to_string(stats.sum.size()) + ", expected " +
                                std::to_string(dim()));
  }
  stats_ = stats;
  Recompute();
}

}  // namespace gw::learner
