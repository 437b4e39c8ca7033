// RunningNormalizer: per-component running mean and standard deviation of the inputs, and
// x_n = clip((x - mean) / max(std, epsilon), -clip, clip), as in the HER baseline (Andrychowicz
// et al. 2017; OpenAI baselines' Normalizer). Sums are kept in double so millions of updates do
// not lose precision; mean/std are recomputed after each Update(). Before the first sample it is
// the identity (mean 0, std 1), as in the baseline.
// Thread safety: none; the learner owns one per input kind, actors get copies of the stats.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "learner/learning/mlp.h"

namespace gw::learner {

struct NormalizerStats {
  Eigen::VectorXd sum, sum_squares;
  double count = 0;
};

class RunningNormalizer {
 public:
  RunningNormalizer(int dim, double clip, double epsilon);

  int dim() const { return static_cast<int>(mean_.size()); }
  double clip() const { return clip_; }
  double epsilon() const { return epsilon_; }
  // Adds samples (dim x N, one per column).
  void Update(const Eigen::Ref<const MatrixF>& samples);
  // out = normalised x (same shape, dim rows). Allocation-free for a fixed-size out.
  void Normalize(const Eigen::Ref<const MatrixF>& x, Eigen::Ref<MatrixF> out) const;

  const VectorF& mean() const { return mean_; }
  const VectorF& std() const { return std_; }
  const NormalizerStats& stats() const { return stats_; }
  void set_stats(const NormalizerStats& stats);  // throws std::invalid_argument on a bad size

 private:
  void Recompute();

  double clip_, epsilon_;
  NormalizerStats stats_;
  VectorF mean_, std_, inv_std_;
};

}  // namespace gw::learner
