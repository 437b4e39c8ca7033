// TrackingDelay: how old the tracked frame is that the policy sees at each control step, as a
// real tracker delivers frames: late, but in order.
//
// The paper models the tracker's delay as normal(mean_s, variance_s2), clipped at 0. Drawn
// afresh at every 133 ms step, a 100 ms standard deviation makes about one frame in six older
// than the frame before it, which no tracker does. Here the delay is an AR(1) process whose
// stationary marginal is that same clipped normal,
//   z_t = rho z_{t-1} + sqrt(1 - rho^2) e_t,  e_t ~ normal(0, 1),
//   d_t = max(0, mean_s + sqrt(variance_s2) z_t),
// with rho = `correlation` per control step, and the observed frame time never goes back:
// d_t <= d_{t-1} + (t - t_{t-1}). At rho 0.9 the step-to-step change has a standard deviation of
// 45 ms, so the ordering bound almost never acts and the marginal stays the paper's (measured in
// tracking_delay_test); at rho 0 it acts often and lowers the mean.
// Each episode starts the process from its stationary distribution. Deterministic per seed.
#pragma once

#include <cstdint>
#include <random>

#include "idl/config/task.pb.h"

namespace gw::actor {

class TrackingDelay {
 public:
  // Throws std::invalid_argument if the config is out of range (negative mean or variance,
  // correlation outside [0, 1)).
  TrackingDelay(const gw::config::TrackingDelayConfig& config, uint64_t seed);

  // A new episode: forgets the last frame time and draws the process's state afresh.
  void Reset();
  // The delay in seconds of the frame observed at t_s (0 when the delay is disabled). t_s must
  // not decrease between calls within an episode.
  double Next(double t_s);

 private:
  gw::config::TrackingDelayConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double z_ = 0;
  bool has_last_ = false;
  double last_t_s_ = 0, last_delay_s_ = 0;
};

}  // namespace gw::actor
