#include "actor_worker/simulated/sim_wire_environment.h"

#include "idl/config/config_loader.h"
#include "sim_core/imaging/field_of_view.h"

namespace gw::actor {

SimWireEnvironment::SimWireEnvironment(const gw::config::SimConfig& sim,
                                       const gw::config::TaskConfig& task,
                                       const gw::sim::VesselTree& vessel)
    : vessel_(vessel),
      period_s_(1.0 / task.control_frequency_hz()),
      limits_{task.max_rotation_speed_rad_s(), task.max_translation_speed_mm_s()},
      simulator_(std::make_unique<gw::sim::Simulator>(sim, vessel, period_s_, limits_)) {
  origin_ = simulator_->carm().ToIsocenterMm(vessel.insertion().point_mm);
  depth_origin_mm_ = simulator_->carm().DepthMm(vessel.insertion().point_mm);
}

double SimWireEnvironment::DepthOf(const Eigen::Vector3d& p) const {
  return simulator_->carm().DepthMm(p) - depth_origin_mm_;
}

Eigen::Vector2d SimWireEnvironment::ProjectToImage(const Eigen::Vector3d& p) const {
  return simulator_->carm().ToIsocenterMm(p) - origin_;
}

void SimWireEnvironment::Fill(const gw::sim::StepOutput& out) {
  frame_.t_s = out.t_s;
  frame_.tracking_image_mm.assign(out.tracking_image_mm.begin(), out.tracking_image_mm.end());
  frame_.tip_mm = out.tip_mm;
  frame_.tip_branch = out.tip_branch;
  frame_.entangled = out.signals.entangled;
  frame_.inserted_mm = out.inserted_mm;
  frame_.base_angle_rad = out.rotation_rad;
}

const WireFrame& SimWireEnvironment::Reset() {
  simulator_->Reset();
  Fill(simulator_->output());
  frame_.t_s = 0;
  return frame_;
}

const WireFrame& SimWireEnvironment::Step(const gw::sim::Action& action) {
  try {
    Fill(simulator_->Step(action));
  } catch (const gw::sim::SimulationError& error) {
    throw EnvironmentError(error.what());
  }
  return frame_;
}

std::unique_ptr<NavigationTask> MakeSimNavigationTask(const gw::config::TaskConfig& task,
                                                      const gw::config::SimConfig& sim,
                                                      const gw::sim::VesselTree& vessel,
                                                      uint64_t seed) {
  const gw::sim::CArm carm(gw::sim::CArmFromConfig(sim.imaging(), vessel));
  const gw::sim::FieldOfViewReport view =
      gw::sim::CheckFieldOfView(carm, vessel, gw::sim::kTaskViewMarginMm);
  if (!view.ok()) throw gw::config::ConfigError(view.Problems("sim.imaging"));
  return std::make_unique<NavigationTask>(
      task, std::make_unique<SimWireEnvironment>(sim, task, vessel), seed);
}

}  // namespace gw::actor
