#include "sim_core/control/drive_ramp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gw::sim {

AxisRamp::AxisRamp(double start_speed, double target_speed, double max_acceleration)
    : start_speed_(start_speed),
      target_speed_(target_speed),
      max_acceleration_(max_acceleration),
      reach_s_(0),
      sign_(target_speed >= start_speed ? 1.0 : -1.0) {
  if (!std::isfinite(start_speed) || !std::isfinite(target_speed))
    throw std::invalid_argument("AxisRamp: the speeds must be finite");
  if (!std::isfinite(max_acceleration) || max_acceleration < 0)
    throw std::invalid_argument("AxisRamp: the acceleration limit must be finite and >= 0");
  if (max_acceleration > 0) reach_s_ = std::abs(target_speed - start_speed) / max_acceleration;
}

double AxisRamp::SpeedAt(double t_s) const {
  if (max_acceleration_ == 0 || t_s >= reach_s_) return target_speed_;
  return start_speed_ + sign_ * max_acceleration_ * t_s;
}

double AxisRamp::DisplacementAt(double t_s) const {
  if (max_acceleration_ == 0) return target_speed_ * t_s;
  const double ramp_s = std::min(t_s, reach_s_);
  const double during_ramp =
      start_speed_ * ramp_s + 0.5 * sign_ * max_acceleration_ * ramp_s * ramp_s;
  return during_ramp + target_speed_ * std::max(0.0, t_s - reach_s_);
}

}  // namespace gw::sim
