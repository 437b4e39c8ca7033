#include "tracker/synthetic/tracking_accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gw::tracker {

double DistanceToPolyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polyline) {
  if (polyline.empty()) return std::numeric_limits<double>::infinity();
  double best = (p - polyline.front()).norm();
  for (size_t k = 1; k < polyline.size(); ++k) {
    const Eigen::Vector2d a = polyline[k - 1], d = polyline[k] - a;
    const double length2 = d.squaredNorm();
    const double t = length2 > 0 ? std::clamp((p - a).dot(d) / length2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * d)).norm());
  }
  return best;
}

void TrackingAccuracy::Add(bool tip_in_view, const std::vector<Eigen::Vector2d>& truth_mm,
                           bool tip_valid, const std::vector<Eigen::Vector2d>& tracked_mm) {
  ++frames_;
  const bool has_points = tip_valid && !tracked_mm.empty() && !truth_mm.empty();
  const double tip_error = has_points ? (tracked_mm.front() - truth_mm.front()).norm()
                                      : std::numeric_limits<double>::infinity();
  if (tip_valid) {
    ++called_valid_;
    if (tip_error > kFalseTipMm) ++false_tips_;
  }
  if (!tip_in_view) return;
  ++visible_;
  if (!has_points) return;
  ++valid_visible_;
  tip_errors_mm_.push_back(tip_error);
  for (const auto& p : tracked_mm) point_errors_mm_.push_back(DistanceToPolyline(p, truth_mm));
}

void TrackingAccuracy::Merge(const TrackingAccuracy& other) {
  frames_ += other.frames_;
  visible_ += other.visible_;
  valid_visible_ += other.valid_visible_;
  called_valid_ += other.called_valid_;
  false_tips_ += other.false_tips_;
  tip_errors_mm_.insert(tip_errors_mm_.end(), other.tip_errors_mm_.begin(),
                        other.tip_errors_mm_.end());
  point_errors_mm_.insert(point_errors_mm_.end(), other.point_errors_mm_.begin(),
                          other.point_errors_mm_.end());
}

AccuracySummary TrackingAccuracy::Summary() const {
  AccuracySummary s;
  s.frames = frames_;
  s.visible_frames = visible_;
  s.valid_frames = valid_visible_;
  s.valid_fraction = visible_ > 0 ? static_cast<double>(valid_visible_) / visible_ : 0;
  s.false_tip_fraction = called_valid_ > 0 ? static_cast<double>(false_tips_) / called_valid_ : 0;
  if (!tip_errors_mm_.empty()) {
    std::vector<double> sorted(tip_errors_mm_);
    std::sort(sorted.begin(), sorted.end());
    s.tip_error_mean_mm = std::accumulate(sorted.begin(), sorted.end(), 0.0) / sorted.size();
    s.tip_error_p95_mm =
        sorted[std::min(sorted.size() - 1, static_cast<size_t>(0.95 * sorted.size()))];
    s.tip_error_max_mm = sorted.back();
  }
  if (!point_errors_mm_.empty()) {
    s.point_error_mean_mm = std::accumulate(point_errors_mm_.begin(), point_errors_mm_.end(), 0.0) /
                            point_errors_mm_.size();
  }
  return s;
}

}  // namespace gw::tracker
