#include "manipulator_agent/twin/twin_motion_model.h"

#include <algorithm>
#include <stdexcept>

namespace gw::manipulator {

TwinMotionModel::TwinMotionModel(const TwinSettings& settings, const gw::config::SimConfig& sim,
                                 const gw::sim::VesselTree& vessel, double control_period_s,
                                 gw::sim::ActionLimits limits)
    : settings_(settings),
      carriage_(settings.carriage),
      simulator_(sim, vessel, control_period_s, limits),
      period_s_(control_period_s) {
  if (!(control_period_s > 0)) throw std::invalid_argument("twin: control period must be > 0");
}

void TwinMotionModel::SetTarget(double translation_mm_s, double rotation_rad_s) {
  carriage_.SetTarget(translation_mm_s, rotation_rad_s);
}

void TwinMotionModel::Estop() { carriage_.Estop(); }

void TwinMotionModel::StartHoming() { carriage_.StartHoming(); }

void TwinMotionModel::Step(double dt_s) {
  carriage_.Step(dt_s);
  pending_s_ += dt_s;
  // A late tick (a slow frame, a stalled machine) catches up period by period, so the wire's
  // history keeps the simulator's step; more than a second behind is dropped, not replayed.
  pending_s_ = std::min(pending_s_, 1.0);
  while (pending_s_ >= period_s_) {
    pending_s_ -= period_s_;
    AdvanceWire();
  }
}

void TwinMotionModel::AdvanceWire() {
  const MotionState c = carriage_.State();
  const gw::sim::StepOutput& now = simulator_.output();
  const gw::sim::ActionLimits& limits = simulator_.limits();
  gw::sim::Action action;
  const double target_mm = settings_.wire_at_home_mm + c.wire_inserted_mm;
  action.translation_mm_s = std::clamp((target_mm - now.inserted_mm) / period_s_,
                                       -limits.max_translation_mm_s, limits.max_translation_mm_s);
  action.rotation_rad_s = std::clamp((c.rotation_rad - now.rotation_rad) / period_s_,
                                     -limits.max_rotation_rad_s, limits.max_rotation_rad_s);
  simulator_.Step(action);
  ++wire_steps_;
}

MotionState TwinMotionModel::State() const {
  MotionState m = carriage_.State();
  m.force_valid = true;
  m.base_force_n = simulator_.output().signals.base_force_n;
  return m;
}

}  // namespace gw::manipulator
