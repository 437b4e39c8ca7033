// RunningNormalizer against a two-pass mean and standard deviation of the same samples, fed in
// uneven batches with a large offset (where a naive single-pass float sum would lose digits),
// and the normalised values against (x - mean) / std, clipped; before any sample the identity,
// so the untrained first policy sees its inputs as they are.
#include "learner/learning/normalizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "learner/learning/learner.h"
#include "tests/learner/learner_test_config.h"

namespace gw::learner {
namespace {

TEST(RunningNormalizer, MatchesATwoPassMeanAndStd) {
  constexpr int kDim = 3;
  std::mt19937_64 rng(5);
  // Component i: offset 1000 i, spread 0.5 (i + 1).
  std::vector<MatrixF> batches;
  int total = 0;
  for (int size : {1, 7, 64, 300, 2, 1000}) {
    MatrixF m(kDim, size);
    for (int j = 0; j < size; ++j) {
      for (int i = 0; i < kDim; ++i) {
        m(i, j) = 1000.0f * i + std::normal_distribution<float>(0, 0.5f * (i + 1))(rng);
      }
    }
    batches.push_back(m);
    total += size;
  }
  RunningNormalizer normalizer(kDim, 5.0, 0.01);
  for (const MatrixF& m : batches) normalizer.Update(m);

  // Two passes in double: the mean, then the mean squared deviation (population variance).
  for (int i = 0; i < kDim; ++i) {
    double sum = 0;
    for (const MatrixF& m : batches) sum += m.row(i).cast<double>().sum();
    const double mean = sum / total;
    double squares = 0;
    for (const MatrixF& m : batches) {
      squares += (m.row(i).cast<double>().array() - mean).square().sum();
    }
    const double sd = std::sqrt(squares / total);
    EXPECT_NEAR(normalizer.mean()[i], mean, 1e-4 * (1 + std::abs(mean))) << "component " << i;
    EXPECT_NEAR(normalizer.std()[i], sd, 2e-3 * sd) << "component " << i;
  }
}

TEST(RunningNormalizer, NormalisesAndClips) {
  RunningNormalizer normalizer(2, 2.0, 0.01);
  MatrixF samples(2, 4);
  samples << 1, 3, 1, 3,  // mean 2, std 1
      10, 10, 30, 30;     // mean 20, std 10
  normalizer.Update(samples);
  MatrixF x(2, 3), out(2, 3);
  x << 2, 3.5, -10,  //
      25, 0, 100;
  normalizer.Normalize(x, out);
  EXPECT_FLOAT_EQ(out(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(out(0, 1), 1.5f);
  EXPECT_FLOAT_EQ(out(0, 2), -2.0f) << "(-10 - 2) / 1 = -12, clipped to -2";
  EXPECT_FLOAT_EQ(out(1, 0), 0.5f);
  EXPECT_FLOAT_EQ(out(1, 1), -2.0f);
  EXPECT_FLOAT_EQ(out(1, 2), 2.0f) << "(100 - 20) / 10 = 8, clipped to 2";
}

TEST(RunningNormalizer, ConstantInputsGetTheEpsilonFloor) {
  RunningNormalizer normalizer(1, 5.0, 0.01);
  normalizer.Update(MatrixF::Constant(1, 10, 4.0f));
  EXPECT_FLOAT_EQ(normalizer.mean()[0], 4.0f);
  EXPECT_FLOAT_EQ(normalizer.std()[0], 0.01f);
}

TEST(RunningNormalizer, WithoutSamplesItIsTheIdentity) {
  RunningNormalizer fresh(3, 5.0, 0.01);
  MatrixF x(3, 2);
  x << -1.0f, 1.0f, 0.25f, -0.5f, 0.9f, 0.0f;
  MatrixF out(3, 2);
  fresh.Normalize(x, out);
  EXPECT_EQ(out, x) << "inputs in [-1, 1] pass unchanged, none clipped at +-5";
  // A checkpoint of a learner that never saw data restores to the same.
  RunningNormalizer restored(3, 5.0, 0.01);
  restored.Update(MatrixF::Constant(3, 4, 2.0f));
  restored.set_stats(fresh.stats());
  restored.Normalize(x, out);
  EXPECT_EQ(out, x);
}

TEST(RunningNormalizer, TheLearnersVersionZeroPolicyDoesNotClipItsInputs) {
  const gw::config::LearnerConfig config = gw::testing::DefaultLearnerConfig();
  const EpisodeDims dims = TaskEpisodeDims(config.task());
  VectorF low, high;
  TaskActionLimits(config.task(), &low, &high);
  Learner learner(config, dims, low, high);
  const auto policy = learner.CurrentPolicy();
  ASSERT_EQ(policy->version, 0);
  // The task's inputs lie in [-1, 1]: with mean 0 and std 1 none reaches the clip of 5.
  EXPECT_EQ(policy->observation_mean, VectorF::Zero(dims.observation));
  EXPECT_EQ(policy->observation_std, VectorF::Ones(dims.observation));
  EXPECT_EQ(policy->goal_mean, VectorF::Zero(dims.goal_input));
  EXPECT_EQ(policy->goal_std, VectorF::Ones(dims.goal_input));
}

}  // namespace
}  // namespace gw::learner
