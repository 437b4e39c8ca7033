#include "tracker/registration/vessel_registration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace gw::tracker {

namespace {

// How strongly a candidate's projected path length may differ from the tracked wire's, its
// distance to the tracked tip, and every branch its path enters count against it, relative to
// the path's mean distance outside the projected lumen (all in pixels). The wire runs inside
// the lumen, not on its centreline, so it cuts corners and its projected length differs from
// the path's by a few per cent: a small weight. Where one view cannot tell a tip on the wall
// of a vessel from a tip just inside a side branch whose ostium projects onto that wall, the
// path with fewer branches wins: a wire enters a side branch only where the image shows it.
constexpr double kLengthWeight = 0.1;
constexpr double kTipWeight = 0.5;
constexpr double kBranchEntryPx = 3.0;

}  // namespace

VesselRegistration::VesselRegistration(const gw::sim::VesselTree& vessel, const gw::sim::CArm& carm,
                                       const gw::config::BackProjectionConfig& config,
                                       int reacquire_after_frames)
    : vessel_(vessel),
      carm_(carm),
      tip_search_px_(config.tip_search_mm() * carm.magnification() /
                     carm.geometry().pixel_pitch_mm),
      max_tip_step_mm_(config.max_tip_step_mm()),
      reacquire_after_frames_(reacquire_after_frames) {
  if (!(config.node_spacing_mm() > 0) || !(config.tip_search_mm() > 0) ||
      !(config.max_tip_step_mm() > 0) || reacquire_after_frames < 1) {
    throw std::invalid_argument(
        "VesselRegistration: node_spacing_mm, tip_search_mm, max_tip_step_mm and "
        "reacquire_after_frames must be > 0");
  }
  BuildNodes(config);
}

void VesselRegistration::BuildNodes(const gw::config::BackProjectionConfig& config) {
  const double spacing_mm = config.node_spacing_mm();
  const double px_per_mm_detector = 1.0 / carm_.geometry().pixel_pitch_mm;
  const auto& branches = vessel_.branches();
  // Every branch resampled, with the graph's undirected edges.
  struct Raw {
    Eigen::Vector3d p;
    double r;
    int branch;
  };
  std::vector<Raw> raw;
  std::vector<std::vector<int>> adjacent;
  std::vector<int> first_of_branch(branches.size(), -1), last_of_branch(branches.size(), -1);
  auto link = [&](int a, int b) {
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  };
  for (size_t b = 0; b < branches.size(); ++b) {
    const auto& points = branches[b].points_mm;
    const auto& radii = branches[b].radii_mm;
    first_of_branch[b] = static_cast<int>(raw.size());
    raw.push_back({points[0], radii[0], static_cast<int>(b)});
    adjacent.emplace_back();
    for (size_t k = 1; k < points.size(); ++k) {
      const double length = (points[k] - points[k - 1]).norm();
      const int pieces = std::max(1, static_cast<int>(std::ceil(length / spacing_mm)));
      for (int i = 1; i <= pieces; ++i) {
        const double t = static_cast<double>(i) / pieces;
        raw.push_back({points[k - 1] + t * (points[k] - points[k - 1]),
                       radii[k - 1] + t * (radii[k] - radii[k - 1]), static_cast<int>(b)});
        adjacent.emplace_back();
        link(static_cast<int>(raw.size()) - 2, static_cast<int>(raw.size()) - 1);
      }
    }
    last_of_branch[b] = static_cast<int>(raw.size()) - 1;
  }
  auto nearest_of_branch = [&](int branch, const Eigen::Vector3d& p) {
    int best = first_of_branch[branch];
    for (int i = first_of_branch[branch]; i <= last_of_branch[branch]; ++i)
      if ((raw[i].p - p).squaredNorm() < (raw[best].p - p).squaredNorm()) best = i;
    return best;
  };
  for (size_t b = 0; b < branches.size(); ++b) {
    const int parent = vessel_.parent_of(static_cast<int>(b));
    if (parent >= 0) link(first_of_branch[b], nearest_of_branch(parent, raw[first_of_branch[b]].p));
  }

  // Root at the insertion; breadth first, so parents come before children. From the root, only
  // the neighbours ahead of the insertion direction are entered.
  const auto& insertion = vessel_.insertion();
  const int root = nearest_of_branch(vessel_.BranchIndex(insertion.branch), insertion.point_mm);
  std::vector<bool> seen(raw.size(), false);
  struct Visit {
    int raw;
    int parent;  // index into nodes_
  };
  std::vector<Visit> queue = {{root, -1}};
  seen[root] = true;
  nodes_.clear();
  for (size_t head = 0; head < queue.size(); ++head) {
    const auto [i, parent] = queue[head];
    Node node;
    node.world_mm = raw[i].p;
    node.px = carm_.ToPixel(raw[i].p);
    node.radius_mm = raw[i].r;
    node.radius_px = raw[i].r * carm_.MagnificationAt(raw[i].p) * px_per_mm_detector;
    node.branch = raw[i].branch;
    node.parent = parent;
    if (parent >= 0) {
      node.branch_entries =
          nodes_[parent].branch_entries + (node.branch != nodes_[parent].branch ? 1 : 0);
      node.depth_mm = nodes_[parent].depth_mm + (node.world_mm - nodes_[parent].world_mm).norm();
      node.path_px = nodes_[parent].path_px + (node.px - nodes_[parent].px).norm();
    }
    nodes_.push_back(node);
    for (int j : adjacent[i]) {
      if (seen[j]) continue;
      if (i == root && (raw[j].p - raw[i].p).dot(insertion.direction) < 0) continue;
      seen[j] = true;
      queue.push_back({j, static_cast<int>(head)});
    }
  }
  cost_.assign(nodes_.size(), 0.0);
}

void VesselRegistration::Reset() {
  previous_tip_ = -1;
  frames_without_fit_ = 0;
  result_ = BackProjection{};
}

void VesselRegistration::Fail(std::string reason) {
  result_ = BackProjection{};
  result_.reason = std::move(reason);
  ++frames_without_fit_;
  if (frames_without_fit_ >= reacquire_after_frames_) previous_tip_ = -1;
}

double VesselRegistration::TreeDistanceMm(int a, int b) const {
  const double da = nodes_[a].depth_mm, db = nodes_[b].depth_mm;
  // Nodes are in breadth-first order, so a parent's index is below its child's: walking the
  // larger index up meets the common ancestor.
  while (a != b) {
    if (a > b)
      a = nodes_[a].parent;
    else
      b = nodes_[b].parent;
  }
  return da + db - 2 * nodes_[a].depth_mm;
}

std::vector<int> VesselRegistration::PathTo(int node) const {
  std::vector<int> path;
  for (int n = node; n >= 0; n = nodes_[n].parent) path.push_back(n);
  std::reverse(path.begin(), path.end());
  return path;
}

Eigen::Vector3d VesselRegistration::PlacePoint(const std::vector<int>& path,
                                               const Eigen::Vector2d& point_px,
                                               size_t* from_index) const {
  // Search back towards the insertion from the previous point's position, within a window of
  // arc length: far enough for a strongly foreshortened stretch, short enough not to jump to a
  // later pass of a wire that loops over itself.
  constexpr double kWindowMm = 20.0;
  const double from_depth = nodes_[path[*from_index]].depth_mm;
  size_t best = *from_index;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t i = *from_index + 1; i-- > 0;) {
    if (from_depth - nodes_[path[i]].depth_mm > kWindowMm) break;
    const double d2 = (nodes_[path[i]].px - point_px).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  *from_index = best;
  // Between the best node and whichever neighbour along the path projects closer to the point.
  Eigen::Vector3d centre = nodes_[path[best]].world_mm;
  double radius_mm = nodes_[path[best]].radius_mm;
  double placed_d2 = best_d2;
  for (size_t other : {best + 1, best - 1}) {
    if (other >= path.size()) continue;  // also catches best - 1 at 0 (wraps around)
    const Node& a = nodes_[path[best]];
    const Node& b = nodes_[path[other]];
    const Eigen::Vector2d ab = b.px - a.px;
    if (ab.squaredNorm() < 1e-12) continue;
    const double t = std::clamp((point_px - a.px).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double d2 = (a.px + t * ab - point_px).squaredNorm();
    if (d2 < placed_d2) {
      placed_d2 = d2;
      centre = a.world_mm + t * (b.world_mm - a.world_mm);
      radius_mm = a.radius_mm + t * (b.radius_mm - a.radius_mm);
    }
  }
  // The point of the pixel's viewing ray closest to the centreline position, within the lumen.
  const Eigen::Vector3d source = carm_.SourceMm();
  const Eigen::Vector3d ray = (carm_.DetectorPointMm(point_px) - source).normalized();
  const Eigen::Vector3d on_ray = source + (centre - source).dot(ray) * ray;
  const Eigen::Vector3d offset = on_ray - centre;
  const double offset_mm = offset.norm();
  return offset_mm <= radius_mm ? on_ray
                                : Eigen::Vector3d(centre + (radius_mm / offset_mm) * offset);
}

const BackProjection& VesselRegistration::Fit(const std::vector<Eigen::Vector2d>& wire_px,
                                              const std::vector<Eigen::Vector2d>& points_px) {
  if (wire_px.size() < 2 || points_px.empty()) {
    Fail("no tracked wire");
    return result_;
  }
  // The distance map of the wire, over its bounding box grown by the largest distance a node
  // may count (beyond it every distance is capped anyway).
  double max_radius_px = 0;
  for (const Node& n : nodes_) max_radius_px = std::max(max_radius_px, n.radius_px);
  const double cap_margin_px = max_radius_px + tip_search_px_;
  Eigen::Vector2d lo = wire_px[0], hi = wire_px[0];
  double wire_length_px = 0;
  for (size_t k = 0; k < wire_px.size(); ++k) {
    lo = lo.cwiseMin(wire_px[k]);
    hi = hi.cwiseMax(wire_px[k]);
    if (k > 0) wire_length_px += (wire_px[k] - wire_px[k - 1]).norm();
  }
  const int margin = static_cast<int>(std::ceil(cap_margin_px)) + 2;
  const cv::Rect box(static_cast<int>(std::floor(lo.x())) - margin,
                     static_cast<int>(std::floor(lo.y())) - margin,
                     static_cast<int>(std::ceil(hi.x() - lo.x())) + 2 * margin + 1,
                     static_cast<int>(std::ceil(hi.y() - lo.y())) + 2 * margin + 1);
  wire_mask_.create(box.size(), CV_8UC1);
  wire_mask_.setTo(255);
  std::vector<cv::Point> polyline;
  polyline.reserve(wire_px.size());
  for (const auto& p : wire_px) {
    polyline.emplace_back(static_cast<int>(std::floor(p.x())) - box.x,
                          static_cast<int>(std::floor(p.y())) - box.y);
  }
  cv::polylines(wire_mask_, polyline, false, cv::Scalar(0), 1, cv::LINE_8);
  cv::distanceTransform(wire_mask_, distance_px_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  // How far the wire passes outside a node's projected lumen (0 while it is inside), capped:
  // a path that leaves the wire pays at most tip_search_px per pixel of its length.
  auto outside_lumen_px = [&](const Node& n) {
    const int u = static_cast<int>(std::floor(n.px.x())) - box.x;
    const int v = static_cast<int>(std::floor(n.px.y())) - box.y;
    const double distance = (u < 0 || v < 0 || u >= box.width || v >= box.height)
                                ? n.radius_px + tip_search_px_
                                : static_cast<double>(distance_px_.at<float>(v, u));
    return std::clamp(distance - n.radius_px, 0.0, tip_search_px_);
  };

  // Accumulated distance along every path, in tree order.
  cost_[0] = 0;
  for (size_t n = 1; n < nodes_.size(); ++n) {
    const Node& node = nodes_[n];
    cost_[n] =
        cost_[node.parent] + outside_lumen_px(node) * (node.px - nodes_[node.parent].px).norm();
  }
  const Eigen::Vector2d& tip_px = wire_px.front();
  const bool continuing = previous_tip_ >= 0;
  // Frames without a fit since the last one each allow another step.
  const double max_step_mm = max_tip_step_mm_ * (1 + frames_without_fit_);
  int best = -1, refused = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t n = 0; n < nodes_.size(); ++n) {
    const Node& node = nodes_[n];
    const Eigen::Vector2d to_tip = tip_px - node.px;
    if (to_tip.norm() > node.radius_px + tip_search_px_) continue;
    // The tip may lie anywhere across the lumen, but it ends where it ends along the vessel:
    // its distance along the projected axis counts in full, across only beyond the radius.
    double along_px = to_tip.norm(), across_px = 0;
    if (node.parent >= 0) {
      const Eigen::Vector2d axis = node.px - nodes_[node.parent].px;
      if (axis.norm() > 1e-6) {
        along_px = std::abs(to_tip.dot(axis.normalized()));
        across_px =
            std::max(0.0, std::sqrt(std::max(0.0, to_tip.squaredNorm() - along_px * along_px)) -
                              node.radius_px);
      }
    }
    const double mean_px = cost_[n] / std::max(node.path_px, 1.0);
    const double cost = mean_px + kLengthWeight * std::abs(node.path_px - wire_length_px) +
                        kTipWeight * (along_px + across_px) + kBranchEntryPx * node.branch_entries;
    if (cost >= best_cost) continue;
    if (continuing && TreeDistanceMm(static_cast<int>(n), previous_tip_) > max_step_mm) {
      ++refused;
      continue;
    }
    best_cost = cost;
    best = static_cast<int>(n);
  }
  if (best < 0) {
    Fail(refused > 0 ? "the tip's only fits are more than max_tip_step_mm along the vessel tree "
                       "from the last fit"
                     : "the tracked tip is outside every registered vessel");
    return result_;
  }

  result_ = BackProjection{};
  result_.valid = true;
  result_.tip_branch = nodes_[best].branch;
  result_.tip_branch_name = vessel_.branches()[result_.tip_branch].name;
  result_.fit_error_px = cost_[best] / std::max(nodes_[best].path_px, 1.0);
  const std::vector<int> path = PathTo(best);
  result_.path_world_mm.reserve(path.size());
  result_.path_px.reserve(path.size());
  for (int n : path) {
    result_.path_world_mm.push_back(nodes_[n].world_mm);
    result_.path_px.push_back(nodes_[n].px);
  }
  size_t from_index = path.size() - 1;
  result_.points_world_mm.reserve(points_px.size());
  for (const auto& p : points_px)
    result_.points_world_mm.push_back(PlacePoint(path, p, &from_index));
  previous_tip_ = best;
  frames_without_fit_ = 0;
  return result_;
}

}  // namespace gw::tracker
