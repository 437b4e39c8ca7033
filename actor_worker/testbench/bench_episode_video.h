// The video of one testbench episode: every fluoroscopy frame the policy acted on, with the
// tracked tip and its trail, the target and its success radius, the branch the tracker names,
// the command, and at the end the outcome (the bench's verdict) held for a second.
//
// Drawing and encoding run on the recorder's own thread, so the control loop never waits for
// them; a frame the bench no longer holds, or one that finds the queue full, is left out and
// counted. MJPG in AVI (OpenCV's own encoder, no codec to install).
#pragma once

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

#include "actor_worker/testbench/bench_io.h"
#include "actor_worker/testbench/bench_session.h"
#include "sim_core/imaging/carm.h"

namespace gw::actor {

class EpisodeVideo {
 public:
  // `io` and the C-arm (the bench's registration) must outlive the recorder; fps = frame rate.
  EpisodeVideo(BenchIo* io, const gw::sim::CArm& carm, const gw::sim::VesselTree& vessel,
               double fps, double success_radius_mm);
  ~EpisodeVideo();

  // Starts a file for an episode to `target_mm` (ends any open one without a verdict).
  void Begin(const std::filesystem::path& path, const Eigen::Vector3d& target_mm,
             const std::string& title);
  void Add(const BenchStepRecord& record);
  // Draws the verdict over the last frame, held for a second, and closes the file; keep false
  // removes it once closed (only failures wanted).
  void End(const std::string& verdict, bool success, bool keep = true);

  // Writes out everything queued and ends the encoder thread; nothing is recorded after it.
  // Counts and files are final only then (the destructor does it too).
  void Finish();

  int frames_written() const;
  int frames_missing() const;  // not held by the bench any more, or the queue was full

 private:
  struct Job {
    enum Kind { kBegin, kFrame, kEnd } kind = kFrame;
    std::filesystem::path path;
    Eigen::Vector3d target_mm = Eigen::Vector3d::Zero();
    std::string text;
    bool success = false;
    bool keep = true;
    BenchStepRecord record;
  };
  void Loop();
  void Push(Job job, bool may_drop);
  Eigen::Vector2d ImageMmToPixel(const Eigen::Vector2d& image_mm) const;

  BenchIo* io_;
  gw::sim::CArm carm_;
  double fps_, success_radius_mm_;
  Eigen::Vector2d origin_iso_mm_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> jobs_;
  bool stop_ = false;
  int written_ = 0, missing_ = 0;
  std::thread thread_;
};

}  // namespace gw::actor
