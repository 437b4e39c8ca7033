// Simulator: the guidewire in a vessel tree, advanced one control step at a time.
//
// Per control step (133.3 ms at 7.5 Hz) the base is driven by a rotation speed and a
// translation speed, clamped to their limits (a clamped or non-finite command is counted and
// flagged, never passed on); the step is split into `substeps` backward-Euler sub-steps
// (newton_step.h). Insertion: material nodes emerge from a clamped introducer at the
// insertion point; the two outermost nodes outside are Dirichlet conditions (position,
// tangent, base twist = commanded rotation). Inserted length stays within
// [min_inserted_mm, max_inserted_length_mm]. With a drive ramp (`drive`, control/drive_ramp.h)
// the base's speed follows the command no faster than the drive's accelerations, carried over
// from step to step (a limit of travel stops it); without one it moves at the commanded speed
// at once. A sub-step that fails, or whose Newton solve ends
// short of 10x its tolerance, is split in two, up to three times (the last level accepts what
// Newton reached); a failure after that throws SimulationError, the state the last good one.
// Deterministic: the same config, vessel and actions give the same trajectory bit for bit.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "idl/config/sim.pb.h"
#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/control/action.h"
#include "sim_core/control/drive_ramp.h"
#include "sim_core/imaging/carm.h"
#include "sim_core/physics/newton_step.h"
#include "sim_core/physics/rod_state.h"
#include "sim_core/physics/wire_model.h"

namespace gw::sim {

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Stall / buckle / entanglement signals of one control step (docs/architecture.md, section 7).
struct WireSignals {
  double insertion_efficiency = 1;  // tip advance along its vessel / insertion advance
  double slack_ratio = 1;           // inserted length / straight distance insertion->tip
  double max_turning_deg = 0;       // sharpest bend of the wire outside the angled tip
  bool fold_back = false;           // a bend beyond 100 deg: the wire folded on itself
  double self_proximity_mm = 1e9;   // closest approach of wire parts >= 10 mm apart along it
  double base_force_n = 0;          // axial force at the base, push > 0
  double twist_lag_rad = 0;         // twist stored between base and tip
  int stalled_steps = 0;            // consecutive steps pushing without the tip advancing
  bool entangled = false;
};

struct StepOutput {
  int step = 0;
  double t_s = 0;
  double inserted_mm = 0;
  double rotation_rad = 0;
  std::vector<Eigen::Vector3d> shape_mm;           // free nodes, tip first
  std::vector<Eigen::Vector3d> tracking_mm;        // every tracking spacing from the tip
  std::vector<Eigen::Vector2d> tracking_image_mm;  // (x, z) on the image plane rel. insertion
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();
  int tip_branch = -1;
  double max_contact_force_n = 0;
  double total_contact_force_n = 0;
  WireSignals signals;
  int newton_iterations = 0;
  bool action_clamped = false;
};

class Simulator {
 public:
  // Throws std::invalid_argument if the drive's accelerations are negative or not finite.
  Simulator(const gw::config::SimConfig& config, const VesselTree& vessel, double control_period_s,
            ActionLimits limits = {});

  // Back to the initial state: initial inserted length, base angle 0, at rest.
  void Reset();
  // One control step. Throws SimulationError if even sub-divided sub-steps fail.
  const StepOutput& Step(const Action& action);

  const StepOutput& output() const { return output_; }
  const RodState& state() const { return state_; }
  const WireModel& wire() const { return wire_; }
  const VesselTree& vessel() const { return vessel_; }
  const CArm& carm() const { return carm_; }
  double control_period_s() const { return control_period_s_; }
  const ActionLimits& limits() const { return limits_; }
  const DriveLimits& drive() const { return drive_; }
  // The base's speed at the end of the last step (the drive's state; the command without a
  // ramp, 0 after a reset).
  const Action& drive_speed() const { return drive_speed_; }
  StepParameters& parameters() { return params_; }  // tests: contact off, damping
  ExternalForces& external_forces() { return external_; }
  uint64_t clamped_actions() const { return clamped_actions_; }
  double min_inserted_mm() const { return min_inserted_mm_; }
  // Static equilibrium at the current insertion (tests against closed forms).
  bool SolveStatic(int iterations);
  // Places the wire anew with the current inserted length and angle (tests set both first).
  void SetInsertion(double inserted_mm, double base_angle_rad);

 private:
  void Place(double inserted_mm, double base_angle_rad);
  int FreeNodesFor(double inserted_mm) const;
  Eigen::Vector3d OnIntroducer(int node, double inserted_mm) const;
  bool AdvanceSubstep(double h, double inserted_from, double inserted_to, double angle_to,
                      int depth);
  void UpdateActive(double inserted_from, double inserted_to);
  void ComputeOutput(bool clamped, double tip_advance_mm, double inserted_advance_mm);

  gw::config::SimConfig config_;
  const VesselTree& vessel_;
  WireModel wire_;
  CArm carm_;
  double control_period_s_;
  ActionLimits limits_;
  DriveLimits drive_;
  Action drive_speed_;
  StepParameters params_;
  ExternalForces external_;
  std::unique_ptr<RodStepper> stepper_;
  RodState state_;
  StepOutput output_;
  Eigen::Vector3d introducer_d1_;  // reference frame of edges on the introducer line
  // Rotation from the wire's rest frame (its model coordinates) to the world frame, at base
  // angle 0: p_world = R_world_rest_ p_rest around the insertion point.
  Eigen::Matrix3d R_world_rest_;
  double min_inserted_mm_ = 0;
  // The base angle when the wire was placed: twist angles are relative to it.
  double base_angle_at_placement_rad_ = 0;
  int step_ = 0;
  int stalled_steps_ = 0;
  uint64_t clamped_actions_ = 0;
  std::vector<Eigen::Vector3d> scratch_;
};

}  // namespace gw::sim
