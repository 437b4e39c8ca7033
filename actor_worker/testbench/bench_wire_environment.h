// BenchWireEnvironment: the navigation task's WireEnvironment over a bench (bench_io.h), so the
// testbench actor runs the policy with exactly the task, observation and outcomes of training.
//
// One control step per new tracked frame: Step sends the action as a velocity command and
// returns with the next valid frame after it (the tracker's real delay, not a simulated one).
// The frame's points are the tracker's, relative to the insertion point on the image plane as in
// simulation; the 3-D tip is the tracker's back-projection onto the registered vessel, and the
// branch the one it names. A frame without a valid, back-projected tip is waited through (the
// manipulator stops the wire by itself on lost tracking); none for `lost_tracking_s` ends the
// episode with an EnvironmentError, as does a manipulator that does not execute the policy's
// commands (FAULT, e-stop, an operator in control).
//
// Reset brings the wire back to the start by itself: retract to start_inserted_mm and turn the
// base back to its encoder's 0 (every turn undone, as the simulator starts untwisted) with
// bounded velocity commands, then wait for a valid frame. With return_to_start off (an operator
// repositioned the wire and confirmed), Reset moves nothing and the episode starts where the
// wire is, its base angle counted from there.
//
// Entanglement, from what the bench sees: the simulator's stall rule on the manipulator's
// encoder and the back-projected tip. A step whose insertion advanced by more than
// stall_min_advance_mm while the tip moved less than stall_tip_fraction of it counts as stalled,
// a step that advanced (or retracted) without stalling resets the count, and stall_steps stalled
// steps in a row are an entanglement. The simulator's other signs (a fold, the wire touching
// itself) need the whole wire in 3-D, which one projection of the tracked points does not give;
// the report sets the twin's ground truth beside these verdicts.
#pragma once

#include <atomic>
#include <memory>

#include "actor_worker/task/wire_environment.h"
#include "actor_worker/testbench/bench_io.h"
#include "sim_core/imaging/carm.h"

namespace gw::actor {

struct BenchSettings {
  double control_period_s = 1.0 / 7.5;
  gw::sim::ActionLimits limits;
  // Wire past the insertion point with the manipulator's carriage at home (its encoder's zero),
  // and where an episode starts (the simulator's initial inserted length).
  double wire_at_home_mm = 25;
  double start_inserted_mm = 25;
  double frame_timeout_s = 1.0;  // no frame at all for this long: the bench is gone
  double lost_tracking_s = 2.0;  // no valid tip for this long: the episode ends
  double reset_timeout_s = 60;   // the return to the start must take less
  double reset_tolerance_mm = 0.5, reset_tolerance_rad = 0.05;
  bool return_to_start = true;
  // Set when the testbench is asked to stop: the return to the start and the waits for a frame
  // end with an EnvironmentError("stopped") at the next frame instead of running out.
  const std::atomic<bool>* stop = nullptr;
  // The stall rule (sim_core/physics/simulator.cc uses the same numbers).
  double stall_min_advance_mm = 0.3;
  double stall_tip_fraction = 0.1;
  int stall_steps = 8;
};

class BenchWireEnvironment : public WireEnvironment {
 public:
  // `vessel` and `io` must outlive the environment; `carm` is the bench's registration.
  BenchWireEnvironment(const gw::sim::VesselTree& vessel, const gw::sim::CArm& carm, BenchIo* io,
                       const BenchSettings& settings);

  const gw::sim::VesselTree& vessel() const override { return vessel_; }
  Eigen::Vector2d ProjectToImage(const Eigen::Vector3d& p_world_mm) const override;
  double DepthOf(const Eigen::Vector3d& p_world_mm) const override;
  gw::sim::ActionLimits limits() const override { return settings_.limits; }
  double control_period_s() const override { return settings_.control_period_s; }
  const WireFrame& Reset() override;
  const WireFrame& Step(const gw::sim::Action& action) override;

  // The newest valid frame, and when the last Step sent its command (epoch seconds), for the
  // testbench's per-step records.
  const TrackedFrame& last_frame() const { return last_; }
  double command_sent_s() const { return command_sent_s_; }
  // Stops the wire (a zero velocity; the manipulator's watchdog would stop it too).
  void Stop() { io_->SendVelocity(0, 0); }

 private:
  // Waits for the next valid frame; throws EnvironmentError after lost_tracking_s, or when the
  // manipulator no longer executes the policy's commands.
  void NextValidFrame();
  void ThrowIfStopped() const;
  void Fill();

  const gw::sim::VesselTree& vessel_;
  gw::sim::CArm carm_;
  BenchIo* io_;
  BenchSettings settings_;
  Eigen::Vector2d origin_;
  double depth_origin_mm_ = 0;
  TrackedFrame last_;
  WireFrame frame_;
  double episode_start_stamp_s_ = 0;
  double reset_rotation_rad_ = 0;
  int stalled_steps_ = 0;
  double command_sent_s_ = 0;
  bool ever_back_projected_ = false;
};

}  // namespace gw::actor
