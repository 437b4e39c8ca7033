#include "tracker/node/tracker_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "deploy/runtime/sample_stats.h"
#include "idl/dds/participant.h"
#include "tracker/node/frame_tracker.h"
#include "tracker/node/topic_frame_source.h"

namespace gw::tracker {

namespace {

using Clock = std::chrono::steady_clock;

std::unique_ptr<FrameSource> OpenSource(gw::dds::Participant& participant,
                                        const TrackerNodeOptions& options) {
  const auto& source = options.config.source();
  switch (source.kind()) {
    case gw::config::FrameSourceConfig::TOPIC:
      return OpenFrameTopic(participant, options.config, options.stop_requested);
    case gw::config::FrameSourceConfig::VIDEO_FILE:
      return OpenVideoFile(source.path(), source.frame_rate_hz());
    case gw::config::FrameSourceConfig::IMAGE_FOLDER:
      return OpenImageFolder(source.path(), source.frame_rate_hz());
    case gw::config::FrameSourceConfig::CAMERA:
      return OpenCamera(source.camera_index());
    default:
      throw FrameSourceError("source.kind " +
                             gw::config::FrameSourceConfig::Kind_Name(source.kind()) +
                             " is not a frame source");
  }
}

void Fill(const TrackedFrame& frame, double spacing_mm, gw::tb::v2::TrackingPoints* sample) {
  sample->frame_seq(frame.frame_seq);
  sample->stamp_s(frame.stamp_s);
  sample->spacing_mm(static_cast<float>(spacing_mm));
  sample->tip_valid(frame.tip_valid());
  sample->reason(frame.reason());
  sample->confidence(frame.refused.empty() ? static_cast<float>(frame.track->confidence) : 0.f);
  auto& image = sample->points_image_mm();
  auto& world = sample->points_world_mm();
  image.clear();
  world.clear();
  sample->tip_branch("");
  if (!frame.tip_valid()) return;
  for (const auto& p : frame.track->points_mm) {
    image.push_back(static_cast<float>(p.x()));
    image.push_back(static_cast<float>(p.y()));
  }
  const BackProjection* back = frame.back_projection;
  if (back && back->valid) {
    for (const auto& p : back->points_world_mm)
      for (int i = 0; i < 3; ++i) world.push_back(static_cast<float>(p[i]));
    sample->tip_branch(back->tip_branch_name);
  }
}

// A bad frame's log line, at most kLinesPerSecond a second; the rest are counted and summed up
// in one line when the second is over.
class BadFrameLog {
 public:
  void Add(uint64_t frame_seq, const std::string& reason) {
    const auto now = Clock::now();
    if (now - window_start_ > std::chrono::seconds(1)) Flush(now);
    if (lines_ < kLinesPerSecond) {
      spdlog::warn("frame {}: {}; published with tip_valid = false", frame_seq, reason);
      ++lines_;
    } else {
      ++suppressed_;
      last_reason_ = reason;
    }
  }
  void Flush(Clock::time_point now = Clock::now()) {
    if (suppressed_ > 0)
      spdlog::warn("{} more bad frames in the last second (the last: {})", suppressed_,
                   last_reason_);
    suppressed_ = 0;
    lines_ = 0;
    window_start_ = now;
  }

 private:
  static constexpr int kLinesPerSecond = 5;
  Clock::time_point window_start_ = Clock::now();
  int lines_ = 0;
  uint64_t suppressed_ = 0;
  std::string last_reason_;
};

}  // namespace

TrackerNodeSummary RunTrackerNode(const TrackerNodeOptions& options) {
  const auto& config = options.config;
  FrameTracker frame_tracker(config);
  gw::dds::Participant participant(gw::dds::ParticipantOptionsFor(config.dds(), "tracker"));
  auto writer = participant.MakeWriter<gw::tb::v2::TrackingPoints>();
  const std::unique_ptr<FrameSource> source = OpenSource(participant, options);
  const bool live = config.source().kind() == gw::config::FrameSourceConfig::TOPIC;
  const bool replayed = config.source().kind() == gw::config::FrameSourceConfig::VIDEO_FILE ||
                        config.source().kind() == gw::config::FrameSourceConfig::IMAGE_FOLDER;
  spdlog::info("tracking {}{}; publishing gw/tb/TrackingPoints on domain {}", source->Describe(),
               frame_tracker.registration()
                   ? ", back-projected onto " + frame_tracker.registration()->vessel().name()
                   : std::string(),
               participant.domain_id());

  if (replayed) {
    // A recording replayed to nobody is wasted: give the testbench (or a monitor) time to join.
    constexpr auto kReaderWait = std::chrono::seconds(10);
    spdlog::info("waiting up to {} s for a reader of gw/tb/TrackingPoints", kReaderWait.count());
    if (!writer.WaitForMatchedReaders(1, kReaderWait)) {
      spdlog::warn("no reader of gw/tb/TrackingPoints joined; replaying anyway");
    } else {
      // Matching is two-sided: the writer has seen the reader, but a best-effort reader drops
      // samples from a writer it has not matched yet, which on a loaded machine can take a few
      // hundred milliseconds more. The first frame of a recording is worth that wait.
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  }

  TrackerNodeSummary summary;
  BadFrameLog bad_frames;
  gw::tb::v2::TrackingPoints sample;
  std::vector<double> ms_per_frame;
  const auto start = Clock::now();  // a replay's frame k is due k / frame_rate_hz after it
  auto last_report = start;
  uint64_t frames_at_report = 0;
  while (!options.stop_requested() &&
         (options.max_frames == 0 || summary.frames < options.max_frames)) {
    std::optional<SourceFrame> frame;
    try {
      frame = source->Next();
    } catch (const FrameSourceError&) {
      // A recording that turns unreadable part way: what was read has been published.
      spdlog::info("stopped after {} frames: tip valid in {}, {} refused", summary.frames,
                   summary.tip_valid, summary.refused);
      throw;
    }
    if (!frame) break;
    if (replayed) {  // a recording plays at its frame rate, as the imaging would deliver it
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                      static_cast<double>(frame->index) / config.source().frame_rate_hz())));
    }
    if (!live) frame->stamp_s = gw::deploy::EpochSeconds();
    const auto t0 = Clock::now();
    const TrackedFrame tracked = frame_tracker.Process(*frame);
    Fill(tracked, config.point_spacing_mm(), &sample);
    writer.Write(sample);
    ms_per_frame.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    ++summary.frames;
    if (tracked.tip_valid()) ++summary.tip_valid;
    if (!tracked.refused.empty()) {
      ++summary.refused;
      bad_frames.Add(tracked.frame_seq, tracked.refused);
    }
    const auto now = Clock::now();
    if (now - last_report > std::chrono::seconds(10)) {
      spdlog::info(
          "{} frames ({:.1f} frames/s), tip valid in {:.1f} %, {} refused, {:.1f} / {:.1f} ms "
          "per frame (p50 / p99)",
          summary.frames,
          (summary.frames - frames_at_report) /
              std::chrono::duration<double>(now - last_report).count(),
          100.0 * summary.tip_valid / summary.frames, summary.refused,
          gw::deploy::Quantile(ms_per_frame, 0.5), gw::deploy::Quantile(ms_per_frame, 0.99));
      ms_per_frame.clear();
      last_report = now;
      frames_at_report = summary.frames;
    }
  }
  bad_frames.Flush();
  spdlog::info("stopped after {} frames: tip valid in {}, {} refused", summary.frames,
               summary.tip_valid, summary.refused);
  return summary;
}

}  // namespace gw::tracker
