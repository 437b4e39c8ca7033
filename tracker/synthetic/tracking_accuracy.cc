#include "tracker/synthetic/tracking_accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gw::tracker {

namespace {

struct Spread {
  double mean = 0, p95 = 0, max = 0;
};

Spread SpreadOf(std::vector<double> values) {
  Spread s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  s.p95 = values[std::min(values.size() - 1, static_cast<size_t>(0.95 * values.size()))];
  s.max = values.back();
  return s;
}

}  // namespace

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
  const Spread tip = SpreadOf(tip_errors_mm_);
  s.tip_error_mean_mm = tip.mean;
  s.tip_error_p95_mm = tip.p95;
  s.tip_error_max_mm = tip.max;
  s.point_error_mean_mm = SpreadOf(point_errors_mm_).mean;
  return s;
}

bool BranchHoldsTip(const gw::sim::VesselTree& vessel, int branch, int true_branch,
                    const Eigen::Vector3d& tip_mm) {
  if (branch < 0) return false;
  if (branch == true_branch) return true;
  const auto& segments = vessel.segments();
  for (size_t i = vessel.first_segment(branch); i < segments.size() && segments[i].branch == branch;
       ++i) {
    if (vessel.QuerySegment(static_cast<int>(i), tip_mm).margin_mm >= 0) return true;
  }
  return false;
}

void BackProjectionAccuracy::Add(bool fitted, const Eigen::Vector3d& fitted_tip_mm,
                                 const Eigen::Vector3d& true_tip_mm, bool branch_holds_true_tip) {
  ++attempts_;
  if (!fitted) return;
  tip_errors_mm_.push_back((fitted_tip_mm - true_tip_mm).norm());
  if (branch_holds_true_tip) ++same_branch_;
}

void BackProjectionAccuracy::Merge(const BackProjectionAccuracy& other) {
  attempts_ += other.attempts_;
  same_branch_ += other.same_branch_;
  tip_errors_mm_.insert(tip_errors_mm_.end(), other.tip_errors_mm_.begin(),
                        other.tip_errors_mm_.end());
}

BackProjectionSummary BackProjectionAccuracy::Summary() const {
  BackProjectionSummary s;
  s.attempts = attempts_;
  const size_t fitted = tip_errors_mm_.size();
  s.fitted_fraction = attempts_ > 0 ? static_cast<double>(fitted) / attempts_ : 0;
  s.branch_agreement = fitted > 0 ? static_cast<double>(same_branch_) / fitted : 0;
  const Spread tip = SpreadOf(tip_errors_mm_);
  s.tip_error_mean_mm = tip.mean;
  s.tip_error_p95_mm = tip.p95;
  return s;
}

}  // namespace gw::tracker
