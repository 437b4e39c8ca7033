#include "actor_worker/bench_node/dds_bench_io.h"

#include <cstring>
#include <opencv2/core.hpp>

#include "deploy/runtime/sample_stats.h"
#include "idl/dds/testbench_names.h"

namespace gw::actor {

namespace tb = gw::tb::v2;
using Clock = std::chrono::steady_clock;

DdsBenchIo::DdsBenchIo(gw::dds::Participant* participant, int keep_images)
    : points_(participant->MakeReader<tb::TrackingPoints>()),
      states_(participant->MakeReader<tb::ManipulatorState>()),
      commands_(participant->MakeWriter<tb::ManipulatorCommand>()),
      keep_images_(keep_images) {
  if (keep_images_ > 0) images_.emplace(participant->MakeReader<tb::FluoroFrame>());
}

void DdsBenchIo::DrainStates() {
  while (std::optional<tb::ManipulatorState> s = states_.TakeNext()) state_ = std::move(s);
}

void DdsBenchIo::DrainImages() {
  if (!images_) return;
  while (std::optional<tb::FluoroFrame> f = images_->TakeNext()) {
    const int type = f->format() == tb::PIXEL_MONO16 ? CV_16UC1 : CV_8UC1;
    const size_t bytes = size_t(f->width()) * f->height() * (type == CV_16UC1 ? 2 : 1);
    if (f->pixels().size() != bytes) continue;  // the tracker refuses it too
    cv::Mat image(f->height(), f->width(), type);
    std::memcpy(image.data, f->pixels().data(), bytes);
    std::lock_guard lock(images_mutex_);
    kept_.emplace_back(f->frame_seq(), std::move(image));
    while (static_cast<int>(kept_.size()) > keep_images_) kept_.pop_front();
  }
}

std::optional<TrackedFrame> DdsBenchIo::NextFrame(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (true) {
    DrainStates();
    DrainImages();
    // The newest frame waiting: frames that queued up while nobody stepped (between episodes,
    // a slow step) are old news, and a policy must act on what the wire does now.
    std::optional<tb::TrackingPoints> newest;
    while (std::optional<tb::TrackingPoints> p = points_.TakeNext()) {
      const double now_s = gw::deploy::EpochSeconds();
      // A tracker that restarted counts from 0 again: after a second of silence any frame is new.
      const bool restarted = have_frame_ && now_s - last_frame_received_s_ > 1.0;
      if (have_frame_ && !restarted && p->frame_seq() <= last_frame_seq_) continue;
      if (newest) ++frames_skipped_;
      newest = std::move(p);
      have_frame_ = true;
      last_frame_seq_ = newest->frame_seq();
      last_frame_received_s_ = now_s;
    }
    if (newest) {
      const tb::TrackingPoints& p = *newest;
      TrackedFrame f;
      f.frame_seq = p.frame_seq();
      f.stamp_s = p.stamp_s();
      f.received_s = last_frame_received_s_;
      f.tip_valid = p.tip_valid();
      f.reason = p.reason();
      f.tip_branch = p.tip_branch();
      const auto& image = p.points_image_mm();
      for (size_t k = 0; k + 1 < image.size(); k += 2)
        f.points_image_mm.emplace_back(image[k], image[k + 1]);
      const auto& world = p.points_world_mm();
      for (size_t k = 0; k + 2 < world.size(); k += 3)
        f.points_world_mm.emplace_back(world[k], world[k + 1], world[k + 2]);
      if (f.tip_valid && f.points_image_mm.empty()) {
        f.tip_valid = false;
        f.reason = "a valid frame without points";
      }
      DrainImages();  // its image came before it; keep it for the video
      return f;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    points_.WaitForData(std::min(left, std::chrono::milliseconds(20)));
  }
}

std::optional<BenchDeviceState> DdsBenchIo::State() {
  DrainStates();
  if (!state_) return std::nullopt;
  const tb::ManipulatorState& s = *state_;
  BenchDeviceState out;
  out.homed = s.homed();
  const bool usable_mode = s.mode() == tb::MANIPULATOR_IDLE || s.mode() == tb::MANIPULATOR_MOVING ||
                           s.mode() == tb::MANIPULATOR_WATCHDOG_STOP;
  out.moving_allowed = s.homed() && !s.estop_latched() && !s.operator_in_control() && usable_mode;
  out.mode = gw::dds::ManipulatorModeName(s.mode());
  if (s.operator_in_control()) out.mode += ", an operator in control";
  if (!s.homed()) out.mode += ", not homed";
  if (!s.fault().empty())
    out.mode += ": " + s.fault();
  else if (!s.reason().empty())
    out.mode += ": " + s.reason();
  out.inserted_mm = s.inserted_mm();
  out.rotation_rad = s.rotation_rad();
  return out;
}

void DdsBenchIo::Send(tb::CommandMode mode, double translation_mm_s, double rotation_rad_s) {
  tb::ManipulatorCommand c;
  c.seq(++seq_);
  c.stamp_s(gw::deploy::EpochSeconds());
  c.mode(mode);
  c.translation_mm_s(static_cast<float>(translation_mm_s));
  c.rotation_rad_s(static_cast<float>(rotation_rad_s));
  c.source("policy");
  commands_.Write(c);
}

void DdsBenchIo::SendVelocity(double translation_mm_s, double rotation_rad_s) {
  Send(tb::COMMAND_VELOCITY, translation_mm_s, rotation_rad_s);
}

void DdsBenchIo::SendHome() { Send(tb::COMMAND_HOME, 0, 0); }

bool DdsBenchIo::CopyImage(uint64_t frame_seq, cv::Mat* image) {
  std::lock_guard lock(images_mutex_);
  for (const auto& [seq, kept] : kept_) {
    if (seq == frame_seq) {
      kept.copyTo(*image);
      return true;
    }
  }
  return false;
}

}  // namespace gw::actor
