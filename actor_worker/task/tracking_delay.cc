#include "actor_worker/task/tracking_delay.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gw::actor {

TrackingDelay::TrackingDelay(const gw::config::TrackingDelayConfig& config, uint64_t seed)
    : config_(config), rng_(seed) {
  if (!(config.mean_s() >= 0) || !(config.variance_s2() >= 0) || !(config.correlation() >= 0) ||
      !(config.correlation() < 1)) {
    throw std::invalid_argument(
        "tracking_delay needs mean_s >= 0, variance_s2 >= 0 and 0 <= correlation < 1, got " +
        std::to_string(config.mean_s()) + ", " + std::to_string(config.variance_s2()) + ", " +
        std::to_string(config.correlation()));
  }
  Reset();
}

void TrackingDelay::Reset() {
  has_last_ = false;
  z_ = normal_(rng_);  // the stationary distribution of z is normal(0, 1)
}

double TrackingDelay::Next(double t_s) {
  if (!config_.enabled()) return 0;
  const double rho = config_.correlation();
  z_ = rho * z_ + std::sqrt(1 - rho * rho) * normal_(rng_);
  double delay_s = std::max(0.0, config_.mean_s() + std::sqrt(config_.variance_s2()) * z_);
  // In order: the frame observed now was acquired no earlier than the one observed before.
  if (has_last_) delay_s = std::min(delay_s, last_delay_s_ + (t_s - last_t_s_));
  has_last_ = true;
  last_t_s_ = t_s;
  last_delay_s_ = delay_s;
  return delay_s;
}

}  // namespace gw::actor
