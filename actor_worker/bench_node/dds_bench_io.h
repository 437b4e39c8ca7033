// DdsBenchIo: the testbench's BenchIo over DDS, as a bench really is wired: TrackingPoints from
// gw-tracker and ManipulatorState from gw-manipulator in, ManipulatorCommand (source "policy",
// the policy writer's ownership strength) out; FluoroFrame too when the episode videos want the
// images (the newest few are kept, by frame_seq).
//
// NextFrame returns the newest frame waiting, higher in frame_seq than every one returned
// before; older ones waiting are skipped (counted): the best-effort TrackingPoints may drop or,
// after a twin restart, start again from 0 (a restart is taken as a new sequence once no frame
// came for a second). The manipulator may use its commands when
// it is homed, not e-stopped, not under an operator, and IDLE, MOVING or WATCHDOG_STOP.
// Thread-safety: one control thread calls everything but CopyImage, which any thread may call.
#pragma once

#include <deque>
#include <memory>
#include <mutex>

#include "actor_worker/testbench/bench_io.h"
#include "idl/dds/participant.h"

namespace gw::actor {

class DdsBenchIo : public BenchIo {
 public:
  // keep_images: subscribe to FluoroFrame and keep the newest `keep_images` frames.
  DdsBenchIo(gw::dds::Participant* participant, int keep_images);

  std::optional<TrackedFrame> NextFrame(std::chrono::milliseconds timeout) override;
  std::optional<BenchDeviceState> State() override;
  void SendVelocity(double translation_mm_s, double rotation_rad_s) override;
  void SendHome() override;
  bool CopyImage(uint64_t frame_seq, cv::Mat* image) override;

  // The raw newest ManipulatorState (reason, fault), for messages.
  const std::optional<gw::tb::v2::ManipulatorState>& raw_state() const { return state_; }
  int tracker_writers() const { return points_.MatchedWriters(); }
  int manipulator_readers() const { return commands_.MatchedReaders(); }
  uint64_t commands_sent() const { return seq_; }
  uint64_t frames_skipped() const { return frames_skipped_; }

 private:
  void DrainStates();
  void DrainImages();
  void Send(gw::tb::v2::CommandMode mode, double translation_mm_s, double rotation_rad_s);

  gw::dds::Reader<gw::tb::v2::TrackingPoints> points_;
  gw::dds::Reader<gw::tb::v2::ManipulatorState> states_;
  gw::dds::Writer<gw::tb::v2::ManipulatorCommand> commands_;
  std::optional<gw::dds::Reader<gw::tb::v2::FluoroFrame>> images_;
  int keep_images_;
  std::optional<gw::tb::v2::ManipulatorState> state_;
  bool have_frame_ = false;
  uint64_t last_frame_seq_ = 0;
  double last_frame_received_s_ = 0;
  uint64_t seq_ = 0;
  uint64_t frames_skipped_ = 0;
  std::mutex images_mutex_;
  std::deque<std::pair<uint64_t, cv::Mat>> kept_;  // oldest first
};

}  // namespace gw::actor
