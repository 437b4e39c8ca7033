#include "tracker/core/skeleton_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace gw::tracker {
namespace {

constexpr int kDu[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDv[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr float kStep[8] = {1.0f, 1.41421356f, 1.0f, 1.41421356f,
                            1.0f, 1.41421356f, 1.0f, 1.41421356f};

}  // namespace

SkeletonGraph::SkeletonGraph(const cv::Mat& skeleton, const Eigen::Vector2d& near_px,
                             double max_start_distance_px, double spur_length_px)
    : cols_(skeleton.cols), rows_(skeleton.rows) {
  CV_Assert(skeleton.type() == CV_8UC1);
  // The start: nearest skeleton pixel (pixel centres at +0.5) within the radius.
  const int radius = static_cast<int>(std::ceil(max_start_distance_px));
  const int u0 = static_cast<int>(std::floor(near_px.x())),
            v0 = static_cast<int>(std::floor(near_px.y()));
  double best = max_start_distance_px * max_start_distance_px;
  for (int v = std::max(0, v0 - radius); v <= std::min(rows_ - 1, v0 + radius); ++v) {
    const uint8_t* row = skeleton.ptr<uint8_t>(v);
    for (int u = std::max(0, u0 - radius); u <= std::min(cols_ - 1, u0 + radius); ++u) {
      if (!row[u]) continue;
      const double du = u + 0.5 - near_px.x(), dv = v + 0.5 - near_px.y();
      if (du * du + dv * dv <= best) {
        best = du * du + dv * dv;
        start_ = cv::Point(u, v);
      }
    }
  }
  if (!has_start()) return;

  // Dijkstra over the skeleton from the start.
  distance_.assign(static_cast<size_t>(cols_) * rows_, std::numeric_limits<float>::infinity());
  previous_.assign(distance_.size(), -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  distance_[Index(start_)] = 0;
  queue.emplace(0.0f, Index(start_));
  std::vector<int> reached;
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > distance_[i]) continue;
    reached.push_back(i);
    const int u = i % cols_, v = i / cols_;
    for (int k = 0; k < 8; ++k) {
      const int nu = u + kDu[k], nv = v + kDv[k];
      if (nu < 0 || nv < 0 || nu >= cols_ || nv >= rows_ || !skeleton.at<uint8_t>(nv, nu)) continue;
      const int j = nv * cols_ + nu;
      const float nd = d + kStep[k];
      if (nd < distance_[j]) {
        distance_[j] = nd;
        previous_[j] = i;
        queue.emplace(nd, j);
      }
    }
  }

  // The shortest-path tree: for every pixel the farthest distance below it, and which child
  // leads there (its main branch). Dijkstra settled pixels in order of distance, so children
  // come after their parents.
  std::vector<float> farthest_below(distance_.size(), 0.0f);
  std::vector<int> main_child;
  main_child.assign(distance_.size(), -1);
  std::vector<uint8_t> has_child(distance_.size(), 0);
  for (size_t k = reached.size(); k-- > 0;) {
    const int i = reached[k];
    farthest_below[i] = std::max(farthest_below[i], distance_[i]);
    const int parent = previous_[i];
    if (parent < 0) continue;
    has_child[static_cast<size_t>(parent)] = 1;
    if (main_child[parent] < 0 || farthest_below[i] > farthest_below[main_child[parent]]) {
      main_child[parent] = i;
      farthest_below[parent] = std::max(farthest_below[parent], farthest_below[i]);
    }
  }
  // Ends: leaves of the tree that no neighbour lies beyond (a redundant pixel of a thinned
  // staircase is a leaf too, but beside the continuing line). A spur's end is one whose branch
  // leaves the main branch less than spur_length_px before it.
  for (int i : reached) {
    if (has_child[static_cast<size_t>(i)] || i == Index(start_)) continue;
    const int u = i % cols_, v = i / cols_;
    bool beyond = false;
    for (int k = 0; k < 8 && !beyond; ++k) {
      const int nu = u + kDu[k], nv = v + kDv[k];
      if (nu >= 0 && nv >= 0 && nu < cols_ && nv < rows_ && skeleton.at<uint8_t>(nv, nu))
        beyond = distance_[nv * cols_ + nu] > distance_[i];
    }
    if (beyond) continue;
    bool spur = false;
    for (int child = i, parent = previous_[i];
         parent >= 0 && distance_[i] - distance_[parent] < spur_length_px;
         child = parent, parent = previous_[parent]) {
      if (main_child[parent] != child) {
        spur = true;
        break;
      }
    }
    if (!spur) ends_.push_back({cv::Point(u, v), distance_[i]});
  }
  std::sort(ends_.begin(), ends_.end(), [](const SkeletonEnd& a, const SkeletonEnd& b) {
    return a.geodesic_px > b.geodesic_px;
  });
}

std::vector<cv::Point> SkeletonGraph::PathTo(cv::Point end) const {
  std::vector<cv::Point> path;
  for (int i = Index(end); i >= 0; i = previous_[i]) path.emplace_back(i % cols_, i / cols_);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace gw::tracker
