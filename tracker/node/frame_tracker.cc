#include "tracker/node/frame_tracker.h"

#include <spdlog/spdlog.h>

#include <cstdio>

#include "idl/config/config_loader.h"
#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/imaging/carm.h"
#include "sim_core/imaging/field_of_view.h"
#include "tracker/core/frame_check.h"
#include "tracker/core/image_plane.h"

namespace gw::tracker {

FrameTracker::FrameTracker(const gw::config::TrackerConfig& config)
    : config_(config), tracker_(config) {
  if (!config.vessel().empty()) {
    const gw::sim::VesselTree vessel = gw::sim::LoadVessel(config.vessel());
    const gw::sim::CArm carm(gw::sim::CArmFromConfig(config.imaging(), vessel));
    // The insertion pixel the tracker searches from must be the vessel's, as this C-arm
    // projects it: otherwise no wire is ever found, and the reason would be far from obvious.
    const Eigen::Vector2d insertion = carm.ToPixel(vessel.insertion().point_mm);
    const Eigen::Vector2d configured(config.insertion_u_px(), config.insertion_v_px());
    if ((insertion - configured).norm() > config.insertion_search_radius_px()) {
      char text[400];
      std::snprintf(text, sizeof text,
                    "insertion_u_px, insertion_v_px: (%.2f, %.2f) is %.1f px from where the "
                    "imaging projects the insertion of '%s', (%.2f, %.2f), more than "
                    "insertion_search_radius_px (%.0f)",
                    configured.x(), configured.y(), (insertion - configured).norm(),
                    vessel.name().c_str(), insertion.x(), insertion.y(),
                    config.insertion_search_radius_px());
      throw gw::config::ConfigError({text});
    }
    const gw::sim::FieldOfViewReport view =
        gw::sim::CheckFieldOfView(carm, vessel, gw::sim::kTaskViewMarginMm);
    for (const std::string& problem : view.Problems("imaging")) spdlog::warn("{}", problem);
    registration_ = std::make_unique<VesselRegistration>(
        vessel, carm, config.back_projection(), config.tip_filter().reacquire_after_frames());
    frame_size_ = cv::Size(config.imaging().width_px(), config.imaging().height_px());
  }
}

FrameTracker::~FrameTracker() = default;

TrackedFrame FrameTracker::Process(const SourceFrame& frame) {
  TrackedFrame out;
  out.frame_seq = frame.index;
  out.stamp_s = frame.stamp_s;
  if (!frame.problem.empty()) {
    out.refused = frame.problem;
    return out;
  }
  try {
    CheckFrame(frame.image, config_.limits());
  } catch (const FrameError& e) {
    out.refused = e.what();
    return out;
  }
  OrientFrame(frame.image, config_.orientation(), &oriented_);
  if (!frame_size_) frame_size_ = oriented_.size();
  if (oriented_.size() != *frame_size_) {
    out.refused = "frame of " + std::to_string(oriented_.cols) + " x " +
                  std::to_string(oriented_.rows) + " px (after orientation), expected " +
                  std::to_string(frame_size_->width) + " x " + std::to_string(frame_size_->height) +
                  (registration_ ? " (the registered C-arm's detector)" : " (the first frame's)");
    return out;
  }
  out.track = &tracker_.Track(oriented_);
  if (registration_) {
    points_px_.clear();
    for (const auto& p : out.track->points_mm) points_px_.push_back(tracker_.plane().ToPixel(p));
    // Only a valid tip is placed; anything else counts as a frame without a fit.
    out.back_projection = &registration_->Fit(
        out.track->tip_valid ? out.track->wire_px : std::vector<Eigen::Vector2d>{}, points_px_);
  }
  return out;
}

}  // namespace gw::tracker
