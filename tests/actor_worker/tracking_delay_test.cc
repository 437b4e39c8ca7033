// TrackingDelay against what a tracker does and what the paper measured: frames arrive in order
// (the observed acquisition time never goes back), and the delay keeps the paper's distribution,
// normal(0.13 s, 0.01 s^2) clipped at 0, whose moments are known in closed form.
#include "actor_worker/task/tracking_delay.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gw::actor {
namespace {

constexpr double kStepS = 1.0 / 7.5;  // the control period
constexpr int kEpisodeSteps = 300;

gw::config::TrackingDelayConfig PaperDelay(double correlation) {
  gw::config::TrackingDelayConfig c;
  c.set_enabled(true);
  c.set_mean_s(0.13);
  c.set_variance_s2(0.01);
  c.set_correlation(correlation);
  return c;
}

// Mean and second moment of max(0, X), X ~ normal(mu, sigma^2).
void ClippedNormalMoments(double mu, double sigma, double* mean, double* second) {
  const double a = mu / sigma;
  const double pdf = std::exp(-0.5 * a * a) / std::sqrt(2 * M_PI);
  const double cdf = 0.5 * std::erfc(-a / std::sqrt(2.0));
  *mean = mu * cdf + sigma * pdf;
  *second = (mu * mu + sigma * sigma) * cdf + mu * sigma * pdf;
}

struct Observed {
  double mean_s = 0, variance_s2 = 0;
  int backward = 0;  // steps whose observed frame is older than the step before's
};

Observed Simulate(const gw::config::TrackingDelayConfig& config, int episodes) {
  TrackingDelay delay(config, 7);
  double sum = 0, sum_squares = 0;
  Observed o;
  for (int e = 0; e < episodes; ++e) {
    delay.Reset();
    double last_frame_s = -1e9;
    for (int k = 1; k <= kEpisodeSteps; ++k) {
      const double t = k * kStepS;
      const double d = delay.Next(t);
      sum += d;
      sum_squares += d * d;
      if (t - d < last_frame_s - 1e-12) ++o.backward;
      last_frame_s = t - d;
    }
  }
  const double n = static_cast<double>(episodes) * kEpisodeSteps;
  o.mean_s = sum / n;
  o.variance_s2 = sum_squares / n - o.mean_s * o.mean_s;
  return o;
}

TEST(TrackingDelay, FramesArriveInOrder) {
  for (const double correlation : {0.0, 0.5, 0.9}) {
    EXPECT_EQ(Simulate(PaperDelay(correlation), 200).backward, 0) << "correlation " << correlation;
  }
}

TEST(TrackingDelay, TheDefaultCorrelationKeepsThePapersDistribution) {
  double mean = 0, second = 0;
  ClippedNormalMoments(0.13, 0.1, &mean, &second);
  const double variance = second - mean * mean;
  // 300,000 steps at rho 0.9 are about 16,000 independent ones: the mean's standard error is
  // ~0.7 ms, the variance's ~1.5 %.
  const Observed o = Simulate(PaperDelay(0.9), 1000);
  EXPECT_NEAR(o.mean_s, mean, 0.004);
  EXPECT_NEAR(o.variance_s2, variance, 0.08 * variance);
}

TEST(TrackingDelay, WithoutCorrelationTheOrderCostsTheMean) {
  // Independent draws would reorder frames; kept in order they are younger on average. This is
  // why the default correlates the delay instead.
  double mean = 0, second = 0;
  ClippedNormalMoments(0.13, 0.1, &mean, &second);
  EXPECT_LT(Simulate(PaperDelay(0.0), 200).mean_s, mean - 0.01);
}

TEST(TrackingDelay, DisabledIsNoDelayAndAFixedDelayIsExact) {
  gw::config::TrackingDelayConfig off = PaperDelay(0.9);
  off.set_enabled(false);
  TrackingDelay none(off, 1);
  EXPECT_EQ(none.Next(1.0), 0.0);
  gw::config::TrackingDelayConfig fixed = PaperDelay(0.9);
  fixed.set_variance_s2(0);
  TrackingDelay exact(fixed, 1);
  for (int k = 1; k < 10; ++k) EXPECT_DOUBLE_EQ(exact.Next(k * kStepS), 0.13);
}

TEST(TrackingDelay, OutOfRangeSettingsAreRefusedByName) {
  for (const double correlation : {-0.1, 1.0}) {
    try {
      TrackingDelay delay(PaperDelay(correlation), 1);
      ADD_FAILURE() << "correlation " << correlation << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("correlation"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gw::actor
