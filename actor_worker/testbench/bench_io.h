// What the testbench actor exchanges with a bench (real, or the digital twin), without saying how:
// the newest tracked frame and the manipulator's state in, velocity commands out. The DDS
// implementation (TrackingPoints, ManipulatorState, ManipulatorCommand) is the testbench
// process's; tests drive BenchWireEnvironment with a scripted one.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gw::actor {

// One TrackingPoints, as the environment needs it.
struct TrackedFrame {
  uint64_t frame_seq = 0;
  double stamp_s = 0;     // acquisition time (epoch seconds)
  double received_s = 0;  // when the testbench took it (epoch seconds)
  bool tip_valid = false;
  std::string reason;                            // why tip_valid is false
  std::vector<Eigen::Vector2d> points_image_mm;  // (x, z) rel. insertion, tip first
  std::vector<Eigen::Vector3d> points_world_mm;  // back-projected onto the vessel, or empty
  std::string tip_branch;
};

// The manipulator's state, as the environment needs it.
struct BenchDeviceState {
  bool homed = false;
  bool moving_allowed = false;  // MOVING or WATCHDOG_STOP: the policy's commands are executed
  std::string mode;             // for messages
  double inserted_mm = 0;       // carriage encoder, from home
  double rotation_rad = 0;
};

class BenchIo {
 public:
  virtual ~BenchIo() = default;
  // The next tracked frame newer than every one returned before, waiting up to `timeout`.
  virtual std::optional<TrackedFrame> NextFrame(std::chrono::milliseconds timeout) = 0;
  // The newest manipulator state (nullopt before the first).
  virtual std::optional<BenchDeviceState> State() = 0;
  virtual void SendVelocity(double translation_mm_s, double rotation_rad_s) = 0;
  virtual void SendHome() = 0;
  // The fluoroscopy frame `frame_seq` as it came (for the episode videos), if the bench still
  // holds it. May be called from another thread than the rest.
  virtual bool CopyImage(uint64_t frame_seq, cv::Mat* image) {
    (void)frame_seq;
    (void)image;
    return false;
  }
};

}  // namespace gw::actor
