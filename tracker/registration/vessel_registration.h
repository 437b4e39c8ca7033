// Back-projection of the tracked wire onto a registered vessel model: the 2-D wire of a frame
// becomes a path along the vessel tree's centrelines, from the insertion point to the branch
// that holds the tip, and the tracked points get 3-D positions on that path.
//
// A single frame cannot say how deep a point lies, but the wire is inside the lumen, and the
// lumen is known: the back-projection is the centreline path whose projection fits the wire.
//
//   - The tree is resampled into nodes every node_spacing_mm along each branch, joined along
//     the branch and from a child's first node to the nearest node of its parent, and rooted at
//     the insertion point (the part of the insertion branch behind the insertion direction is
//     not reachable). Every node has one path from the insertion: the wire's possible shapes
//     are these paths, so a back-projection can never jump between branches that are not
//     connected.
//   - A frame: the tracked wire (pixels) is drawn into a distance map; each node accumulates,
//     from its parent, how far the wire passes outside its projected lumen (the distance of
//     its projection to the wire beyond its projected radius) weighted by the projected length
//     of its edge (one pass in tree order). A node whose projection lies within its projected
//     radius plus tip_search_mm of the tracked tip is a candidate; its cost is that mean
//     distance along its path, plus how much the projected path is longer or shorter than the
//     wire, plus the tip's distance along the vessel (across it only beyond the radius), plus
//     a constant for every branch the path enters. The cheapest candidate is the tip.
//   - Between frames the tip moves along the tree: a candidate farther than max_tip_step_mm
//     (measured along the tree, through the branches' common ancestor; once more for every
//     frame without a fit since) from the previous fit's tip is refused, until
//     reacquire_after_frames frames in a row had no fit (the wire was pulled back out of view, or
//     tracking was lost). A frame whose every candidate is refused has no back-projection, with the
//     reason.
//   - Each tracked point (tip first) is then matched to the chosen path's position whose
//     projection is nearest, searched from the previous point's position back towards the
//     insertion, so the 3-D points keep the 2-D points' order. The point itself is where the
//     viewing ray through its pixel passes closest to that centreline position (kept within
//     the lumen's radius of it): it projects onto the tracked pixel, so the wire's offset from
//     the centreline across the image is kept, and only its depth inside the lumen, which one
//     view cannot see, is the centreline's.
//
// Units: mm in the world (the vessel model's frame), pixels as the tracker's (centre of the
// top-left pixel at (0.5, 0.5)). Thread-compatible: one instance per tracked sequence.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "idl/config/tracker.pb.h"
#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/imaging/carm.h"

namespace gw::tracker {

struct BackProjection {
  bool valid = false;
  std::string reason;   // why not valid; empty when valid
  int tip_branch = -1;  // index into VesselTree::branches()
  std::string tip_branch_name;
  // Mean distance by which the wire passes outside the chosen path's projected lumen.
  double fit_error_px = 0;
  // One 3-D point per tracked point, in the same order (tip first); empty unless valid.
  std::vector<Eigen::Vector3d> points_world_mm;
  // The chosen centreline path, insertion first, and its projection (for overlays).
  std::vector<Eigen::Vector3d> path_world_mm;
  std::vector<Eigen::Vector2d> path_px;
};

class VesselRegistration {
 public:
  VesselRegistration(const gw::sim::VesselTree& vessel, const gw::sim::CArm& carm,
                     const gw::config::BackProjectionConfig& config, int reacquire_after_frames);

  // wire_px: the tracked wire, tip first, ending at the insertion (TrackResult::wire_px);
  // points_px: the tracked points to place, tip first. An empty wire (no wire found this
  // frame) counts as a frame without a fit.
  const BackProjection& Fit(const std::vector<Eigen::Vector2d>& wire_px,
                            const std::vector<Eigen::Vector2d>& points_px);
  void Reset();

  const gw::sim::VesselTree& vessel() const { return vessel_; }
  const gw::sim::CArm& carm() const { return carm_; }
  size_t node_count() const { return nodes_.size(); }
  const BackProjection& last() const { return result_; }

 private:
  struct Node {
    Eigen::Vector3d world_mm;
    Eigen::Vector2d px;
    double radius_mm = 0;
    double radius_px = 0;
    int branch = -1;
    int parent = -1;         // towards the insertion; -1 at the root
    double depth_mm = 0;     // arc length from the insertion along the tree
    double path_px = 0;      // projected length of the path from the insertion
    int branch_entries = 0;  // branches entered on the way from the insertion
  };

  void BuildNodes(const gw::config::BackProjectionConfig& config);
  double TreeDistanceMm(int a, int b) const;
  void Fail(std::string reason);
  // The path from the root to `node`, root first.
  std::vector<int> PathTo(int node) const;
  Eigen::Vector3d PlacePoint(const std::vector<int>& path, const Eigen::Vector2d& point_px,
                             size_t* from_index) const;

  gw::sim::VesselTree vessel_;
  gw::sim::CArm carm_;
  double tip_search_px_;
  double max_tip_step_mm_;
  int reacquire_after_frames_;
  std::vector<Node> nodes_;  // in tree order: a parent before its children
  int previous_tip_ = -1;
  int frames_without_fit_ = 0;
  BackProjection result_;
  // Scratch, reused frame to frame.
  cv::Mat wire_mask_, distance_px_;
  std::vector<double> cost_;
};

}  // namespace gw::tracker
