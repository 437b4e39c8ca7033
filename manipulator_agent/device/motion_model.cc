#include "manipulator_agent/device/motion_model.h"

#include <algorithm>
#include <cmath>

namespace gw::manipulator {

namespace {

double Approach(double from, double to, double max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}

}  // namespace

RampMotionModel::RampMotionModel(const RampMotionSettings& settings)
    : s_(settings), x_(settings.start_inserted_mm) {}

void RampMotionModel::SetTarget(double translation_mm_s, double rotation_rad_s) {
  if (homing_) return;  // homing runs to its end (or an e-stop)
  target_v_ =
      std::clamp(translation_mm_s, -s_.max_translation_speed_mm_s, s_.max_translation_speed_mm_s);
  target_w_ = std::clamp(rotation_rad_s, -s_.max_rotation_speed_rad_s, s_.max_rotation_speed_rad_s);
  braking_hard_ = false;
}

void RampMotionModel::Estop() {
  target_v_ = target_w_ = 0;
  braking_hard_ = true;
  homing_ = false;
}

void RampMotionModel::StartHoming() {
  homing_ = true;
  braking_hard_ = false;
  target_v_ = -s_.homing_speed_mm_s;
  target_w_ = 0;
}

void RampMotionModel::Step(double dt_s) {
  const double factor = braking_hard_ ? s_.estop_deceleration_factor : 1.0;
  v_ = Approach(v_, target_v_, s_.translation_acceleration_mm_s2 * factor * dt_s);
  w_ = Approach(w_, target_w_, s_.rotation_acceleration_rad_s2 * factor * dt_s);
  const double before = x_;
  x_ += v_ * dt_s;
  theta_ += w_ * dt_s;
  // The hard limit switches stop the carriage where they are.
  if (x_ <= s_.travel_min_mm) {
    x_ = s_.travel_min_mm;
    if (v_ < 0) v_ = 0;
    if (homing_) {  // home found: the encoder counts from here
      homing_ = false;
      target_v_ = 0;
      encoder_zero_ = x_ + s_.home_offset_mm;
    }
  }
  if (x_ >= s_.travel_max_mm) {
    x_ = s_.travel_max_mm;
    if (v_ > 0) v_ = 0;
  }
  // Backlash: the wire follows the carriage once the slack on its side is taken up.
  const double half = 0.5 * s_.backlash_mm;
  wire_offset_ = std::clamp(wire_offset_ - (x_ - before), -half, half);
}

MotionState RampMotionModel::State() const {
  MotionState m;
  m.inserted_mm = x_ - encoder_zero_;
  m.rotation_rad = theta_;
  m.translation_speed_mm_s = v_;
  m.rotation_speed_rad_s = w_;
  m.at_min_switch = x_ <= s_.travel_min_mm;
  m.at_max_switch = x_ >= s_.travel_max_mm;
  m.wire_inserted_mm = x_ + wire_offset_ - encoder_zero_;
  m.force_valid = s_.force_sensor;
  if (m.force_valid)
    m.base_force_n =
        s_.obstacle_stiffness_n_per_mm * std::max(0.0, x_ + wire_offset_ - s_.obstacle_at_mm);
  return m;
}

}  // namespace gw::manipulator
