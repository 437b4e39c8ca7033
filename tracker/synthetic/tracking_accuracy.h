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

#include "sim_core/anatomy/vessel_tree.h"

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

// How well the back-projection (tracker/registration/) places the tip in 3-D, over the frames
// whose tip the tracker called valid: the distance of the back-projected tip to the true one
// (world mm), and whether the branch it names holds the true tip (is the simulator's tip branch,
// or its lumen contains the true tip: at an ostium, where the lumens overlap, both hold it).
struct BackProjectionSummary {
  int attempts = 0;            // frames with a valid tip
  double fitted_fraction = 0;  // ... that got a back-projection
  double tip_error_mean_mm = 0, tip_error_p95_mm = 0;
  double branch_agreement = 0;  // fitted frames naming a branch that holds the true tip
};

class BackProjectionAccuracy {
 public:
  void Add(bool fitted, const Eigen::Vector3d& fitted_tip_mm, const Eigen::Vector3d& true_tip_mm,
           bool branch_holds_true_tip);
  void Merge(const BackProjectionAccuracy& other);
  BackProjectionSummary Summary() const;

 private:
  int attempts_ = 0, same_branch_ = 0;
  std::vector<double> tip_errors_mm_;
};

// The branch holds the simulator's tip: it is the simulator's tip branch, or its lumen contains
// the tip.
bool BranchHoldsTip(const gw::sim::VesselTree& vessel, int branch, int true_branch,
                    const Eigen::Vector3d& tip_mm);

// Distance from a point to a polyline.
double DistanceToPolyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polyline);

}  // namespace gw::tracker
