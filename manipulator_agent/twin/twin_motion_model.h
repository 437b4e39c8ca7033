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
// reports is the simulator's axial force at the base. With translation slip, the wire moves by
// (1 - slip) of each carriage movement, so the encoder and the wire drift apart as on rollers.
//
// What the simulator knows beyond the device (tip, branch, contact forces) is ground truth for
// the twin's own log, never for the host: wire() is for gw-twin's renderer and records.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "idl/config/sim.pb.h"
#include "manipulator_agent/device/motion_model.h"
#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/physics/simulator.h"

namespace gw::manipulator {

struct TwinSettings {
  RampMotionSettings carriage;
  double wire_at_home_mm = 25;  // inserted wire with the carriage at its encoder's zero
  // Device gaps (idl/config/twin.proto): commands slower than the dead band do not move the
  // carriage; the rollers pass on (1 - slip) of the carriage's translation to the wire.
  double dead_band_mm_s = 0, dead_band_rad_s = 0;
  double translation_slip = 0;
  // Step the simulator on a thread of its own (gw-twin): the device then answers its host at
  // once whatever a simulator step costs, as firmware does. Off (tests): Step() steps the
  // simulator itself, deterministically.
  bool wire_on_own_thread = false;
};

class TwinMotionModel : public MotionModel {
 public:
  // `vessel` must outlive the model.
  TwinMotionModel(const TwinSettings& settings, const gw::config::SimConfig& sim,
                  const gw::sim::VesselTree& vessel, double control_period_s,
                  gw::sim::ActionLimits limits);
  ~TwinMotionModel() override;

  void SetTarget(double translation_mm_s, double rotation_rad_s) override;
  void Estop() override;
  void StartHoming() override;
  bool homing() const override { return carriage_.homing(); }
  // Throws gw::sim::SimulationError if the simulator fails even with sub-divided steps (on its
  // own thread: from the next Step()).
  void Step(double dt_s) override;
  MotionState State() const override;

  // The simulated wire after its latest control step (shared, never changed once published),
  // and how many steps it has made.
  std::shared_ptr<const gw::sim::StepOutput> wire() const;
  uint64_t wire_steps() const;
  // Constant after construction (the C-arm, the wire's build): safe from any thread.
  const gw::sim::Simulator& simulator() const { return simulator_; }
  // Periods whose step was dropped because the simulator thread was a second behind.
  uint64_t dropped_steps() const;

 private:
  // Where the carriage (through the rollers) wants the wire at the end of one period.
  struct WireTarget {
    double inserted_mm = 0, rotation_rad = 0;
  };
  void QueueWireStep();
  void StepWireTo(const WireTarget& target);  // the simulator's thread, or Step() without one
  void WireLoop();

  TwinSettings settings_;
  RampMotionModel carriage_;
  gw::sim::Simulator simulator_;
  double period_s_;
  double pending_s_ = 0;  // carriage time not yet passed on to the wire
  double carriage_wire_mm_ = 0;  // the carriage's wire position at the last wire step
  double wire_mm_ = 0;           // where the rollers put the wire (= the carriage without slip)

  // The simulator side; mutex_ guards everything below. It is held for a few instructions at a
  // time (no copy, no allocation inside): the device loop takes it, and a real-time thread must
  // not wait long on one that a normal thread holds.
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<WireTarget> targets_;
  bool stop_ = false;
  uint64_t wire_steps_ = 0, dropped_steps_ = 0;
  std::shared_ptr<const gw::sim::StepOutput> latest_;
  double latest_base_force_n_ = 0;
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace gw::manipulator
