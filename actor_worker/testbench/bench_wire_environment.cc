#include "actor_worker/testbench/bench_wire_environment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gw::actor {

namespace {

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f s", s);
  return text;
}

}  // namespace

BenchWireEnvironment::BenchWireEnvironment(const gw::sim::VesselTree& vessel,
                                           const gw::sim::CArm& carm, BenchIo* io,
                                           const BenchSettings& settings)
    : vessel_(vessel), carm_(carm), io_(io), settings_(settings) {
  if (io_ == nullptr) throw std::invalid_argument("BenchWireEnvironment: no bench");
  if (!(settings_.control_period_s > 0) || !(settings_.frame_timeout_s > 0) ||
      !(settings_.lost_tracking_s > 0) || !(settings_.reset_timeout_s > 0))
    throw std::invalid_argument("BenchWireEnvironment: periods and timeouts must be > 0");
  origin_ = carm_.ToIsocenterMm(vessel_.insertion().point_mm);
  depth_origin_mm_ = carm_.DepthMm(vessel_.insertion().point_mm);
}

Eigen::Vector2d BenchWireEnvironment::ProjectToImage(const Eigen::Vector3d& p) const {
  return carm_.ToIsocenterMm(p) - origin_;
}

double BenchWireEnvironment::DepthOf(const Eigen::Vector3d& p) const {
  return carm_.DepthMm(p) - depth_origin_mm_;
}

void BenchWireEnvironment::ThrowIfStopped() const {
  if (settings_.stop != nullptr && settings_.stop->load()) throw EnvironmentError("stopped");
}

void BenchWireEnvironment::NextValidFrame() {
  double invalid_since_s = -1;
  while (true) {
    ThrowIfStopped();
    const std::optional<TrackedFrame> frame = io_->NextFrame(std::chrono::milliseconds(
        static_cast<int64_t>(std::lround(settings_.frame_timeout_s * 1000))));
    if (!frame) {
      std::string why = "no tracked frame for " + Seconds(settings_.frame_timeout_s) +
                        ": the tracker or the bench is gone";
      if (const std::optional<BenchDeviceState> state = io_->State();
          state && !state->moving_allowed)
        why += "; the manipulator: " + state->mode;
      throw EnvironmentError(why);
    }
    if (const std::optional<BenchDeviceState> state = io_->State();
        state && !state->moving_allowed) {
      throw EnvironmentError("the manipulator does not execute the policy's commands (" +
                             state->mode + ")");
    }
    if (frame->tip_valid && !frame->points_world_mm.empty()) {
      last_ = *frame;
      ever_back_projected_ = true;
      return;
    }
    // A tip the tracker could not place on the vessel counts as not tracked: success is judged
    // in 3-D. A tracker that never places one has no vessel model, which the error says.
    std::string reason = frame->tip_valid ? "no back-projection onto the vessel" : frame->reason;
    if (frame->tip_valid && !ever_back_projected_)
      reason += " (does the tracker have the vessel? tracker config 'vessel')";
    // Lost tracking is timed on the frames' own clock, as the tracker saw it.
    if (invalid_since_s < 0) invalid_since_s = frame->stamp_s;
    if (frame->stamp_s - invalid_since_s > settings_.lost_tracking_s)
      throw EnvironmentError("tracking lost for " + Seconds(frame->stamp_s - invalid_since_s) +
                             ": " + reason);
  }
}

void BenchWireEnvironment::Fill() {
  const Eigen::Vector3d previous_tip_mm = frame_.tip_mm;
  const double previous_inserted_mm = frame_.inserted_mm;
  frame_.t_s = last_.stamp_s - episode_start_stamp_s_;
  frame_.tracking_image_mm = last_.points_image_mm;
  frame_.tip_mm = last_.points_world_mm.front();
  frame_.tip_branch = vessel_.BranchIndex(last_.tip_branch);
  if (const std::optional<BenchDeviceState> state = io_->State()) {
    frame_.inserted_mm = settings_.wire_at_home_mm + state->inserted_mm;
    frame_.base_angle_rad = state->rotation_rad - reset_rotation_rad_;
  }
  const double advance_mm = frame_.inserted_mm - previous_inserted_mm;
  const double tip_advance_mm = (frame_.tip_mm - previous_tip_mm).norm();
  if (advance_mm > settings_.stall_min_advance_mm &&
      tip_advance_mm < settings_.stall_tip_fraction * advance_mm) {
    ++stalled_steps_;
  } else if (advance_mm > settings_.stall_min_advance_mm || advance_mm < 0) {
    stalled_steps_ = 0;
  }
  // Once entangled, the episode's verdict stays (as the simulator's task keeps it).
  frame_.entangled = frame_.entangled || stalled_steps_ >= settings_.stall_steps;
}

const WireFrame& BenchWireEnvironment::Reset() {
  // Back to the start with bounded commands, paced by the frames (which also keeps the
  // manipulator's watchdog fed); half the task's speeds, a proportional approach.
  const double target_mm = settings_.start_inserted_mm - settings_.wire_at_home_mm;
  double waited_s = 0;
  while (settings_.return_to_start) {
    ThrowIfStopped();
    const std::optional<BenchDeviceState> state = io_->State();
    if (state) {
      const double dx = target_mm - state->inserted_mm;
      // Every turn undone, as the simulator starts an episode untwisted.
      const double dr = -state->rotation_rad;
      if (std::abs(dx) <= settings_.reset_tolerance_mm &&
          std::abs(dr) <= settings_.reset_tolerance_rad) {
        reset_rotation_rad_ = state->rotation_rad;
        break;
      }
      const double v =
          std::clamp(dx / settings_.control_period_s, -0.5 * settings_.limits.max_translation_mm_s,
                     0.5 * settings_.limits.max_translation_mm_s);
      const double w =
          std::clamp(dr / settings_.control_period_s, -0.5 * settings_.limits.max_rotation_rad_s,
                     0.5 * settings_.limits.max_rotation_rad_s);
      io_->SendVelocity(v, w);
    }
    if (!io_->NextFrame(std::chrono::milliseconds(
            static_cast<int64_t>(std::lround(settings_.frame_timeout_s * 1000)))))
      throw EnvironmentError("no tracked frame for " + Seconds(settings_.frame_timeout_s) +
                             " while returning to the start");
    waited_s += settings_.control_period_s;
    if (waited_s > settings_.reset_timeout_s)
      throw EnvironmentError("the wire did not return to the start within " +
                             Seconds(settings_.reset_timeout_s));
  }
  io_->SendVelocity(0, 0);
  if (!settings_.return_to_start) {
    const std::optional<BenchDeviceState> state = io_->State();
    if (!state) throw EnvironmentError("no manipulator state: is gw-manipulator running?");
    reset_rotation_rad_ = state->rotation_rad;
  }
  NextValidFrame();
  episode_start_stamp_s_ = last_.stamp_s;
  stalled_steps_ = 0;
  frame_.entangled = false;
  Fill();
  frame_.t_s = 0;
  // The first frame of an episode is its reference: nothing has stalled yet.
  stalled_steps_ = 0;
  frame_.entangled = false;
  return frame_;
}

const WireFrame& BenchWireEnvironment::Step(const gw::sim::Action& action) {
  const double v = std::clamp(action.translation_mm_s, -settings_.limits.max_translation_mm_s,
                              settings_.limits.max_translation_mm_s);
  const double w = std::clamp(action.rotation_rad_s, -settings_.limits.max_rotation_rad_s,
                              settings_.limits.max_rotation_rad_s);
  command_sent_s_ =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  io_->SendVelocity(std::isfinite(v) ? v : 0, std::isfinite(w) ? w : 0);
  NextValidFrame();
  Fill();
  return frame_;
}

}  // namespace gw::actor
