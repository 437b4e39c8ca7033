// One frame, good or bad, to what the tracker reports for it: the 2-D track and, with a
// registered vessel model, its back-projection. What the process publishes and what the
// latency benchmark measures, without DDS.
//
// A frame is refused (tip_valid = false, with the reason) when its source could not decode it,
// it fails the frame checks (frame_check.h), or its size differs from the first frame's (the
// insertion pixel and the registration belong to one frame geometry); with a vessel model, also
// when its size is not the registered C-arm's detector. A refused frame leaves the track as it
// was: the next good frame is gated against the last good one.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "idl/config/tracker.pb.h"
#include "tracker/core/wire_tracker.h"
#include "tracker/io/frame_source.h"
#include "tracker/registration/vessel_registration.h"

namespace gw::tracker {

struct TrackedFrame {
  uint64_t frame_seq = 0;
  double stamp_s = 0;
  std::string refused;                 // why the frame was not tracked; empty if it was
  const TrackResult* track = nullptr;  // null when refused
  const BackProjection* back_projection = nullptr;  // null without a vessel model or refused
  bool tip_valid() const { return refused.empty() && track->tip_valid; }
  // Why tip_valid() is false ("" when it is true).
  std::string reason() const { return refused.empty() ? track->reason : refused; }
};

class FrameTracker {
 public:
  // Loads config.vessel() (if set) for the back-projection; throws what LoadVessel throws.
  explicit FrameTracker(const gw::config::TrackerConfig& config);
  ~FrameTracker();

  TrackedFrame Process(const SourceFrame& frame);

  const WireTracker& tracker() const { return tracker_; }
  const VesselRegistration* registration() const { return registration_.get(); }
  const cv::Mat& oriented() const { return oriented_; }

 private:
  gw::config::TrackerConfig config_;
  WireTracker tracker_;
  std::unique_ptr<VesselRegistration> registration_;
  std::optional<cv::Size> frame_size_;
  cv::Mat oriented_;
  std::vector<Eigen::Vector2d> points_px_;
};

}  // namespace gw::tracker
