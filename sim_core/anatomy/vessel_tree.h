// VesselTree: the vessel lumen as a tree of centreline polylines with a radius per point
// (a union of tapered tubes), built once and then const (the MuJoCo model/data split).
//
// Invariants, checked by the constructor (VesselError names the branch and point):
//  - every branch has >= 2 points, finite coordinates, radius > 0, and a unique name;
//  - a child's parent exists, is listed before it, and the child's first point lies inside
//    the parent's lumen; the insertion point lies inside its branch's lumen.
// Geometry queries work on segments (consecutive point pairs, capsules with linearly varying
// radius). Each segment knows its topological neighbours (previous/next in its branch, and
// every segment of another branch whose tube overlaps its own: where two vessels share lumen),
// so a wire node can be restricted to segments near its last one: it can never tunnel through
// a wall into a neighbouring vessel, and the branch holding it comes for free. Units: mm.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace gw::sim {

using Vec3 = Eigen::Vector3d;

class VesselError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BranchSpec {
  std::string name;
  std::string parent;     // empty for the root
  bool navigable = true;  // a "larger branch reachable by hand": targets may be drawn from it
  std::vector<Vec3> points_mm;
  std::vector<double> radii_mm;
};

struct InsertionSpec {
  std::string branch;
  Vec3 point_mm = Vec3::Zero();
  Vec3 direction = Vec3::UnitZ();  // into the vessel; normalised on construction
};

struct VesselSpec {
  std::string name;
  std::vector<BranchSpec> branches;
  InsertionSpec insertion;
};

struct Segment {
  int branch = -1;
  int index = -1;  // segment index inside its branch
  Vec3 a_mm, b_mm;
  double ra_mm = 0, rb_mm = 0;
  std::vector<int> neighbours;  // adjacent along its branch, or overlapping (excluding itself)
  // Segments within two hops (excluding itself): what a wire node is tested against. One hop
  // is not enough at a junction, where the parent's rounded end would hide the child's lumen
  // beyond the child's first (short) segment and trap the wire.
  std::vector<int> near;
  // A bounding sphere: no point farther than bound_mm from centre_mm lies inside this tube,
  // and a point at distance d has a margin of at most bound_mm - d. Lets a query skip tubes
  // that cannot beat the best margin found so far.
  Vec3 centre_mm = Vec3::Zero();
  double bound_mm = 0;
};

// Where a point sits relative to one segment's tube.
struct LumenQuery {
  int segment = -1;
  double margin_mm = 0;          // radius - distance to the axis: > 0 inside, < 0 outside
  Vec3 outward = Vec3::UnitX();  // unit vector from the axis to the point
  Vec3 axis_point_mm = Vec3::Zero();
  double radius_mm = 0;
};

class VesselTree {
 public:
  explicit VesselTree(VesselSpec spec);

  const std::string& name() const { return spec_.name; }
  const std::vector<BranchSpec>& branches() const { return spec_.branches; }
  const std::vector<Segment>& segments() const { return segments_; }
  const InsertionSpec& insertion() const { return spec_.insertion; }
  int insertion_segment() const { return insertion_segment_; }
  int parent_of(int branch) const { return parents_[branch]; }
  int BranchIndex(const std::string& name) const;  // -1 if absent
  // First segment index of a branch; segments of a branch are contiguous.
  int first_segment(int branch) const { return first_segment_[branch]; }

  // Geometry of the point relative to one segment's tube.
  LumenQuery QuerySegment(int segment, const Vec3& p_mm) const;
  // Best (largest margin) of `segment` and its near set (two hops).
  LumenQuery QueryNear(int segment, const Vec3& p_mm) const;
  // The segments that can hold QueryNear(segment, p) for every p within radius_mm of
  // centre_mm, given `at_centre` = QueryNear(segment, centre_mm): `segment` first, then those
  // of its near set that the bounding spheres do not rule out, in QueryNear's order. A point
  // that moves little is then queried against these few tubes with QueryNear's result.
  // Writes at most `capacity` into `out` and returns how many qualify (more than capacity:
  // the list is incomplete, query the near set).
  int CandidatesNear(int segment, const Vec3& centre_mm, const LumenQuery& at_centre,
                     double radius_mm, int capacity, int* out) const;
  // QueryNear restricted to a CandidatesNear list: equal to it for the points within the
  // list's radius of its centre.
  LumenQuery QueryCandidates(const int* candidates, int count, const Vec3& p_mm) const;
  // Walks from `segment` towards the point through neighbours until the best segment stops
  // changing (at most max_hops hops). The result is topologically connected to the start.
  LumenQuery Track(int segment, const Vec3& p_mm, int max_hops = 4) const;
  // Best segment over the whole tree (for set-up and tests; not for stepping).
  LumenQuery QueryGlobal(const Vec3& p_mm) const;
  // Hops between two segments in the neighbour graph (-1 if farther than limit).
  int Hops(int from, int to, int limit) const;

  // True if branch `ancestor` is `branch` or one of its ancestors.
  bool IsAncestorOrSelf(int ancestor, int branch) const;
  // Axis-aligned bounding box of every tube (points +- radius).
  void Bounds(Vec3* lo_mm, Vec3* hi_mm) const;
  // Whether the wire can be at centreline point `k` of `branch`: everywhere but the insertion
  // branch behind the insertion point (the wire enters there and goes along `direction`).
  bool WireCanReach(int branch, size_t k) const;
  // Bounding box of the tubes the wire can reach (points +- radius where WireCanReach): what a
  // C-arm must see.
  void ReachableBounds(Vec3* lo_mm, Vec3* hi_mm) const;
  double BranchLength(int branch) const;
  // Point on a branch's centreline at arc length s from its start (clamped).
  Vec3 PointAlong(int branch, double s_mm) const;

 private:
  // Bounding box of the tubes (points +- radius), of all or only of those WireCanReach.
  void TubeBounds(bool reachable_only, Vec3* lo_mm, Vec3* hi_mm) const;
  // The best tube of one branch (set-up checks).
  LumenQuery QueryBranch(int branch, const Vec3& p_mm) const;
  // The largest margin of `first` and `others` in that order, the first of equals winning:
  // QueryNear and QueryCandidates both, so a candidate list gives the near set's answer.
  LumenQuery BestOf(int first, const int* others, int count, const Vec3& p_mm) const;
  // True if no point of the segment's tube can have a margin above margin_mm at p.
  bool CannotBeat(int segment, const Vec3& p_mm, double margin_mm) const;

  VesselSpec spec_;
  std::vector<int> parents_;
  std::vector<int> first_segment_;
  std::vector<Segment> segments_;
  int insertion_segment_ = -1;
};

}  // namespace gw::sim
