// How well tracked points match the truth, over many frames.
//
// Per frame with the tip in view (the truth's tip at least a wire diameter inside the image):
//  - tip error: distance between the tracked and the true tip (image plane, mm), if valid;
//  - point error: for every tracked point, its distance to the true wire polyline (tracked
//    points are spaced along the projected wire, the truth along the 3-D wire, so points are
//    compared with the curve, not index by index);
//  - valid: the tracker said tip_valid; a false tip: valid with a tip error above 5 mm.
// Frames whose tip is out of view count only if the tracker called them valid (a false tip
// when its tip error exceeds 5 mm).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gw::tracker {

struct AccuracySummary {
  int frames = 0;
  int visible_frames = 0;
  int valid_frames = 0;  // among the visible ones
  double tip_error_mean_mm = 0, tip_error_p95_mm = 0, tip_error_max_mm = 0;
  double point_error_mean_mm = 0;
  double valid_fraction = 0;      // valid / visible
  double false_tip_fraction = 0;  // false tips / frames called valid
};

class TrackingAccuracy {
 public:
  static constexpr double kFalseTipMm = 5.0;

  void Add(bool tip_in_view, const std::vector<Eigen::Vector2d>& truth_mm, bool tip_valid,
           const std::vector<Eigen::Vector2d>& tracked_mm);
  void Merge(const TrackingAccuracy& other);
  AccuracySummary Summary() const;

 private:
  int frames_ = 0, visible_ = 0, valid_visible_ = 0, called_valid_ = 0, false_tips_ = 0;
  std::vector<double> tip_errors_mm_, point_errors_mm_;
};

// Distance from a point to a polyline.
double DistanceToPolyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polyline);

}  // namespace gw::tracker
