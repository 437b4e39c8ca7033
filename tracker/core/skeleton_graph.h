// The wire's skeleton (one-pixel-wide, from thinning) as a graph: geodesic distances from the
// skeleton pixel nearest the insertion point, the ends the tip may be at, and the path to one.
//
// Geodesics run along 8-connected skeleton pixels (steps of 1 and sqrt 2). An end is a leaf of
// the shortest-path tree that no skeleton neighbour lies beyond; ends of spurs (a side branch
// shorter than spur_length_px, left by thinning a thick or noisy ridge) are not tip candidates.
// Where the wire crosses itself or a vessel edge joins it the skeleton has junctions, and the
// geodesic takes the shorter way: the tip is still an end, which is what the tracker needs.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace gw::tracker {

struct SkeletonEnd {
  cv::Point pixel;     // in the skeleton image
  double geodesic_px;  // from the start
};

class SkeletonGraph {
 public:
  // skeleton: CV_8UC1, non-zero on the skeleton. The start is the skeleton pixel nearest
  // `near` within max_start_distance_px; without one, has_start() is false.
  SkeletonGraph(const cv::Mat& skeleton, const Eigen::Vector2d& near_px,
                double max_start_distance_px, double spur_length_px);

  bool has_start() const { return start_.x >= 0; }
  cv::Point start() const { return start_; }
  // Ends reachable from the start, farthest first.
  const std::vector<SkeletonEnd>& ends() const { return ends_; }
  // Pixels from the start to `end`, both included (end must be reachable).
  std::vector<cv::Point> PathTo(cv::Point end) const;

 private:
  int Index(cv::Point p) const { return p.y * cols_ + p.x; }

  int cols_ = 0, rows_ = 0;
  cv::Point start_{-1, -1};
  std::vector<float> distance_;
  std::vector<int> previous_;
  std::vector<SkeletonEnd> ends_;
};

}  // namespace gw::tracker
