// The tip's track: a constant-velocity Kalman filter in the image plane (mm), one step per
// frame, used to gate measurements: a tip farther than gate_mm from the prediction is an
// outlier (a vessel edge, a crossing, noise) and is not taken.
//
// The filter does not smooth what is published: the policy was trained on positions without
// lag, so the tracker reports the measured tip and uses the filter only to decide which
// measurement to believe.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "idl/config/tracker.pb.h"

namespace gw::tracker {

class TipFilter {
 public:
  explicit TipFilter(const gw::config::TipFilterConfig& config);

  // Where the tip is expected in the next frame; empty without a track. Call once per frame.
  std::optional<Eigen::Vector2d> Predict();
  // True if `tip_mm` lies within the gate of the last prediction (always true without a track).
  bool Accepts(const Eigen::Vector2d& tip_mm) const;
  // Takes an accepted measurement.
  void Update(const Eigen::Vector2d& tip_mm);
  // A frame without an accepted tip: the velocity is forgotten (a lost tip stops the wire), and
  // after reacquire_after_frames of them the track is dropped.
  void Miss();
  bool tracking() const { return tracking_; }
  double gate_mm() const { return gate_mm_; }

 private:
  double process_variance_, measurement_variance_, gate_mm_;
  int reacquire_after_frames_;
  bool tracking_ = false;
  int misses_ = 0;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();  // x, z, vx, vz (mm, mm per frame)
  Eigen::Matrix4d p_ = Eigen::Matrix4d::Identity();
  std::optional<Eigen::Vector2d> prediction_;
};

}  // namespace gw::tracker
