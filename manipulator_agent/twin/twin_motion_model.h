// The digital twin's MotionModel: the manipulator's carriage (RampMotionModel: acceleration
// limits, limit switches, homing, backlash) driving a simulated wire in a simulated phantom
// (sim_core), so that gw-twin behind the device protocol is moved exactly as hardware would be.
//
// The carriage runs at the firmware's tick; the wire at the simulator's control period. At
// each period the simulator is steered to where the carriage put the wire: its insertion to
// wire_at_home_mm plus the carriage's wire position (backlash included), its base rotation to
// the carriage's, each as the speed that gets there in one period, within the task's limits.
// The wire cannot leave the introducer (the simulator's minimum insertion), so a carriage
// retracted past it leaves the wire there until it comes back. The base force the device
// reports is the simulator's axial force at the base.
//
// What the simulator knows beyond the device (tip, branch, contact forces) is ground truth for
// the twin's own log, never for the host: wire() is for gw-twin's renderer and records.
#pragma once

#include <cstdint>

#include "idl/config/sim.pb.h"
#include "manipulator_agent/device/motion_model.h"
#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/physics/simulator.h"

namespace gw::manipulator {

struct TwinSettings {
  RampMotionSettings carriage;
  double wire_at_home_mm = 25;  // inserted wire with the carriage at its encoder's zero
};

class TwinMotionModel : public MotionModel {
 public:
  // `vessel` must outlive the model.
  TwinMotionModel(const TwinSettings& settings, const gw::config::SimConfig& sim,
                  const gw::sim::VesselTree& vessel, double control_period_s,
                  gw::sim::ActionLimits limits);

  void SetTarget(double translation_mm_s, double rotation_rad_s) override;
  void Estop() override;
  void StartHoming() override;
  bool homing() const override { return carriage_.homing(); }
  // Throws gw::sim::SimulationError if the simulator fails even with sub-divided steps.
  void Step(double dt_s) override;
  MotionState State() const override;

  // The simulated wire after its latest control step, and how many steps it has made.
  const gw::sim::StepOutput& wire() const { return simulator_.output(); }
  uint64_t wire_steps() const { return wire_steps_; }
  const gw::sim::Simulator& simulator() const { return simulator_; }

 private:
  void AdvanceWire();

  TwinSettings settings_;
  RampMotionModel carriage_;
  gw::sim::Simulator simulator_;
  double period_s_;
  double pending_s_ = 0;  // carriage time not yet passed on to the wire
  uint64_t wire_steps_ = 0;
};

}  // namespace gw::manipulator
