#include "manipulator_agent/twin/twin_motion_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gw::manipulator {

namespace {
constexpr size_t kMaxQueuedWireSteps = 8;  // about a second at 7.5 Hz
}  // namespace

TwinMotionModel::TwinMotionModel(const TwinSettings& settings, const gw::config::SimConfig& sim,
                                 const gw::sim::VesselTree& vessel, double control_period_s,
                                 gw::sim::ActionLimits limits)
    : settings_(settings),
      carriage_(settings.carriage),
      simulator_(sim, vessel, control_period_s, limits),
      period_s_(control_period_s) {
  if (!(control_period_s > 0)) throw std::invalid_argument("twin: control period must be > 0");
  if (!(settings.translation_slip >= 0 && settings.translation_slip < 1))
    throw std::invalid_argument("twin: translation slip must be in [0, 1)");
  if (!(settings.dead_band_mm_s >= 0 && settings.dead_band_rad_s >= 0))
    throw std::invalid_argument("twin: dead bands must be >= 0");
  carriage_wire_mm_ = wire_mm_ = carriage_.State().wire_inserted_mm;
  latest_ = std::make_shared<const gw::sim::StepOutput>(simulator_.output());
  if (settings_.wire_on_own_thread) worker_ = std::thread([this] { WireLoop(); });
}

TwinMotionModel::~TwinMotionModel() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void TwinMotionModel::SetTarget(double translation_mm_s, double rotation_rad_s) {
  if (std::abs(translation_mm_s) < settings_.dead_band_mm_s) translation_mm_s = 0;
  if (std::abs(rotation_rad_s) < settings_.dead_band_rad_s) rotation_rad_s = 0;
  carriage_.SetTarget(translation_mm_s, rotation_rad_s);
}

void TwinMotionModel::Estop() { carriage_.Estop(); }

void TwinMotionModel::StartHoming() { carriage_.StartHoming(); }

void TwinMotionModel::Step(double dt_s) {
  {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }
  carriage_.Step(dt_s);
  pending_s_ += dt_s;
  // A late tick (a slow frame, a stalled machine) catches up period by period, so the wire's
  // history keeps the simulator's step; more than a second behind is dropped, not replayed.
  pending_s_ = std::min(pending_s_, 1.0);
  while (pending_s_ >= period_s_) {
    pending_s_ -= period_s_;
    QueueWireStep();
  }
}

void TwinMotionModel::QueueWireStep() {
  const MotionState c = carriage_.State();
  wire_mm_ += (1.0 - settings_.translation_slip) * (c.wire_inserted_mm - carriage_wire_mm_);
  carriage_wire_mm_ = c.wire_inserted_mm;
  const WireTarget target{settings_.wire_at_home_mm + wire_mm_, c.rotation_rad};
  if (!worker_.joinable()) {
    StepWireTo(target);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    targets_.push_back(target);
    while (targets_.size() > kMaxQueuedWireSteps) {
      targets_.pop_front();
      ++dropped_steps_;
    }
  }
  wake_.notify_all();
}

void TwinMotionModel::StepWireTo(const WireTarget& target) {
  // Only this thread steps the simulator; its output is read here without the lock.
  const gw::sim::StepOutput& now = simulator_.output();
  const gw::sim::ActionLimits& limits = simulator_.limits();
  gw::sim::Action action;
  action.translation_mm_s = std::clamp((target.inserted_mm - now.inserted_mm) / period_s_,
                                       -limits.max_translation_mm_s, limits.max_translation_mm_s);
  action.rotation_rad_s = std::clamp((target.rotation_rad - now.rotation_rad) / period_s_,
                                     -limits.max_rotation_rad_s, limits.max_rotation_rad_s);
  simulator_.Step(action);
  auto published = std::make_shared<const gw::sim::StepOutput>(simulator_.output());
  const double base_force_n = published->signals.base_force_n;
  std::lock_guard lock(mutex_);
  latest_.swap(published);  // the old one is freed below, outside the lock
  latest_base_force_n_ = base_force_n;
  ++wire_steps_;
}

void TwinMotionModel::WireLoop() {
  while (true) {
    WireTarget target;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || !targets_.empty(); });
      if (stop_) return;
      target = targets_.front();
      targets_.pop_front();
    }
    try {
      StepWireTo(target);
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      return;  // a failed simulator is not stepped again; the device reports it
    }
  }
}

std::shared_ptr<const gw::sim::StepOutput> TwinMotionModel::wire() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

uint64_t TwinMotionModel::wire_steps() const {
  std::lock_guard lock(mutex_);
  return wire_steps_;
}

uint64_t TwinMotionModel::dropped_steps() const {
  std::lock_guard lock(mutex_);
  return dropped_steps_;
}

MotionState TwinMotionModel::State() const {
  MotionState m = carriage_.State();
  m.force_valid = true;
  std::lock_guard lock(mutex_);
  m.base_force_n = latest_base_force_n_;
  return m;
}

}  // namespace gw::manipulator
