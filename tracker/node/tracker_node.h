// The tracker process on the DDS domain: frames in (the FluoroFrame topic by default, or a
// video, image folder or camera as config.source says), one TrackingPoints out per frame.
//
// Every frame that arrives gets exactly one TrackingPoints with its frame_seq and acquisition
// stamp: tracked points (tip first, point_spacing_mm apart, image-plane mm relative to the
// insertion), the back-projection's points_world_mm and tip_branch when a vessel is registered,
// or tip_valid = false with the reason and no points: nothing stale is ever republished. A bad
// frame is logged (at most five lines a second, then a count) and never ends the process.
// Files and folders are replayed at source.frame_rate_hz, once a reader of TrackingPoints has
// joined (or after 10 s without one).
//
// Progress: a log line every 10 s (frames, frames/s, valid tips, refused frames, ms per frame
// p50/p99). Ends when the source ends, after max_frames, or when stop_requested() says so.
#pragma once

#include <cstdint>
#include <functional>

#include "idl/config/tracker.pb.h"

namespace gw::tracker {

struct TrackerNodeOptions {
  gw::config::TrackerConfig config;
  uint64_t max_frames = 0;  // 0: no limit
  std::function<bool()> stop_requested = [] { return false; };
};

struct TrackerNodeSummary {
  uint64_t frames = 0;     // TrackingPoints published
  uint64_t tip_valid = 0;  // ... with tip_valid
  uint64_t refused = 0;    // ... for frames that could not be tracked at all
};

// Throws gw::dds::DdsError (participant), FrameSourceError (a file source that cannot be
// opened, or a recording that turns out truncated: after its readable frames were published),
// or what FrameTracker's constructor throws (an unloadable vessel).
TrackerNodeSummary RunTrackerNode(const TrackerNodeOptions& options);

}  // namespace gw::tracker
