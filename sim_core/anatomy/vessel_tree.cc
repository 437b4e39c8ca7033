#include "sim_core/anatomy/vessel_tree.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

namespace gw::sim {
namespace {

std::string Where(const BranchSpec& b, size_t point) {
  return "branch '" + b.name + "' point " + std::to_string(point);
}

bool Finite(const Vec3& v) { return v.allFinite(); }

// The minimum over [0, 1] of a convex function, by golden-section search (to ~1e-6).
template <typename F>
double MinimiseConvex(const F& f) {
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int iteration = 0; iteration < 30; ++iteration) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - kInvPhi * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + kInvPhi * (hi - lo), f2 = f(x2);
    }
  }
  return std::min({f(0.0), f(1.0), f1, f2});
}

// Whether two tapered tubes share a region of lumen: each is the union of the spheres of
// radius r(t) around a(t) = a + t (b - a), so they overlap where some pair of spheres does,
// that is where min over (s, t) of |a1(s) - a2(t)| - r1(s) - r2(t) < 0. The norm of an affine
// map is convex and the radii are linear, so the function is convex in (s, t), and so is its
// partial minimum over t: two nested one-dimensional searches find the global minimum.
bool TubesOverlap(const Segment& p, const Segment& q) {
  auto gap = [&](double s, double t) {
    const Vec3 ps = p.a_mm + s * (p.b_mm - p.a_mm), qt = q.a_mm + t * (q.b_mm - q.a_mm);
    return (ps - qt).norm() - (p.ra_mm + s * (p.rb_mm - p.ra_mm)) -
           (q.ra_mm + t * (q.rb_mm - q.ra_mm));
  };
  const double least =
      MinimiseConvex([&](double s) { return MinimiseConvex([&](double t) { return gap(s, t); }); });
  return least < 0.0;
}

}  // namespace

VesselTree::VesselTree(VesselSpec spec) : spec_(std::move(spec)) {
  std::map<std::string, int> index;
  if (spec_.branches.empty()) throw VesselError("vessel tree '" + spec_.name + "' has no branch");
  for (size_t i = 0; i < spec_.branches.size(); ++i) {
    const BranchSpec& b = spec_.branches[i];
    if (b.name.empty()) throw VesselError("branch " + std::to_string(i) + " has no name");
    if (index.count(b.name)) throw VesselError("duplicate branch name '" + b.name + "'");
    if (b.points_mm.size() < 2) {
      throw VesselError("branch '" + b.name + "' needs at least 2 points, has " +
                        std::to_string(b.points_mm.size()));
    }
    if (b.radii_mm.size() != b.points_mm.size()) {
      throw VesselError("branch '" + b.name + "' has " + std::to_string(b.points_mm.size()) +
                        " points but " + std::to_string(b.radii_mm.size()) + " radii");
    }
    for (size_t k = 0; k < b.points_mm.size(); ++k) {
      if (!Finite(b.points_mm[k]) || !std::isfinite(b.radii_mm[k])) {
        throw VesselError(Where(b, k) + " is not a finite number (NaN or infinity)");
      }
      if (b.radii_mm[k] <= 0) {
        throw VesselError(Where(b, k) + ": radius must be > 0, got " +
                          std::to_string(b.radii_mm[k]));
      }
      if (k > 0 && (b.points_mm[k] - b.points_mm[k - 1]).norm() < 1e-9) {
        throw VesselError(Where(b, k) + " repeats the previous point");
      }
    }
    index[b.name] = static_cast<int>(i);
  }
  // Parents, in order: a parent must come first so segments of a parent exist for junctions.
  parents_.assign(spec_.branches.size(), -1);
  for (size_t i = 0; i < spec_.branches.size(); ++i) {
    const BranchSpec& b = spec_.branches[i];
    if (b.parent.empty()) {
      if (i != 0)
        throw VesselError("branch '" + b.name +
                          "' has no parent; only the first "
                          "branch (the root) may have none");
      continue;
    }
    auto it = index.find(b.parent);
    if (it == index.end()) {
      throw VesselError("branch '" + b.name + "' names parent '" + b.parent +
                        "', which does not exist");
    }
    if (it->second >= static_cast<int>(i)) {
      throw VesselError("branch '" + b.name + "' must come after its parent '" + b.parent + "'");
    }
    parents_[i] = it->second;
  }
  if (!spec_.branches[0].parent.empty()) {
    throw VesselError("the first branch '" + spec_.branches[0].name + "' must be the root");
  }

  // Segments, contiguous per branch, linked along each branch.
  for (size_t i = 0; i < spec_.branches.size(); ++i) {
    const BranchSpec& b = spec_.branches[i];
    first_segment_.push_back(static_cast<int>(segments_.size()));
    for (size_t k = 0; k + 1 < b.points_mm.size(); ++k) {
      Segment s;
      s.branch = static_cast<int>(i);
      s.index = static_cast<int>(k);
      s.a_mm = b.points_mm[k];
      s.b_mm = b.points_mm[k + 1];
      s.ra_mm = b.radii_mm[k];
      s.rb_mm = b.radii_mm[k + 1];
      const int id = static_cast<int>(segments_.size());
      if (k > 0) {
        s.neighbours.push_back(id - 1);
        segments_[id - 1].neighbours.push_back(id);
      }
      segments_.push_back(s);
    }
  }
  // Junctions. Every child must start inside its parent's lumen...
  for (size_t i = 1; i < spec_.branches.size(); ++i) {
    const BranchSpec& b = spec_.branches[i];
    const double margin_mm = QueryBranch(parents_[i], b.points_mm[0]).margin_mm;
    if (margin_mm <= 0) {
      throw VesselError("branch '" + b.name + "' starts " + std::to_string(-margin_mm) +
                        " mm outside its parent '" + b.parent +
                        "': a child's first point must lie inside the parent's lumen");
    }
  }
  // ... and two tubes of different branches are neighbours wherever they overlap: the region
  // they share is lumen, so a wire node may pass from one to the other there. Linking only
  // the child's first segment to the parent segments around its start is not enough: a vein
  // leaving at a shallow angle overlaps its parent for 20 mm and more, and a node tracked in
  // the parent there would meet the parent's wall inside the vein's lumen, a wall that does
  // not exist (porcine_liver: vena hepatica intermedia, 30 deg off the IVC, stopped every
  // wire 23.6 mm in, where it leaves the IVC).
  for (Segment& seg : segments_) {
    seg.centre_mm = 0.5 * (seg.a_mm + seg.b_mm);
    seg.bound_mm = 0.5 * (seg.b_mm - seg.a_mm).norm() + std::max(seg.ra_mm, seg.rb_mm);
  }
  for (size_t s = 0; s < segments_.size(); ++s) {
    for (size_t t = s + 1; t < segments_.size(); ++t) {
      const Segment &p = segments_[s], &q = segments_[t];
      if (p.branch == q.branch || (p.centre_mm - q.centre_mm).norm() >= p.bound_mm + q.bound_mm) {
        continue;
      }
      if (TubesOverlap(p, q)) {
        segments_[s].neighbours.push_back(static_cast<int>(t));
        segments_[t].neighbours.push_back(static_cast<int>(s));
      }
    }
  }

  for (auto& seg : segments_) {
    std::vector<int> near = seg.neighbours;
    for (int n1 : seg.neighbours) {
      for (int n2 : segments_[n1].neighbours) near.push_back(n2);
    }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    const int self = static_cast<int>(&seg - segments_.data());
    near.erase(std::remove(near.begin(), near.end(), self), near.end());
    // Closest first: a query then finds a good margin early and skips more of the rest.
    std::stable_sort(near.begin(), near.end(), [&](int a, int b) {
      return (segments_[a].centre_mm - seg.centre_mm).squaredNorm() <
             (segments_[b].centre_mm - seg.centre_mm).squaredNorm();
    });
    seg.near = std::move(near);
  }

  // Insertion.
  const int insertion_branch = BranchIndex(spec_.insertion.branch);
  if (insertion_branch < 0) {
    throw VesselError("insertion branch '" + spec_.insertion.branch + "' does not exist");
  }
  if (!Finite(spec_.insertion.point_mm) || !Finite(spec_.insertion.direction) ||
      spec_.insertion.direction.norm() < 1e-9) {
    throw VesselError("insertion point and direction must be finite, direction non-zero");
  }
  spec_.insertion.direction.normalize();
  const LumenQuery best = QueryBranch(insertion_branch, spec_.insertion.point_mm);
  if (best.margin_mm <= 0) {
    throw VesselError("insertion point lies " + std::to_string(-best.margin_mm) +
                      " mm outside the lumen of branch '" + spec_.insertion.branch + "'");
  }
  insertion_segment_ = best.segment;
}

int VesselTree::BranchIndex(const std::string& name) const {
  for (size_t i = 0; i < spec_.branches.size(); ++i) {
    if (spec_.branches[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

LumenQuery VesselTree::QuerySegment(int segment, const Vec3& p) const {
  const Segment& s = segments_[segment];
  const Vec3 ab = s.b_mm - s.a_mm;
  const double t = std::clamp((p - s.a_mm).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  LumenQuery q;
  q.segment = segment;
  q.axis_point_mm = s.a_mm + t * ab;
  q.radius_mm = s.ra_mm + t * (s.rb_mm - s.ra_mm);
  const Vec3 d = p - q.axis_point_mm;
  const double dist = d.norm();
  // On the axis the outward direction is arbitrary but must be a unit vector ⊥ the axis.
  q.outward = dist > 1e-12 ? Vec3(d / dist) : Vec3(ab.unitOrthogonal());
  q.margin_mm = q.radius_mm - dist;
  return q;
}

bool VesselTree::CannotBeat(int segment, const Vec3& p, double margin_mm) const {
  const Segment& s = segments_[segment];
  const double slack_mm = s.bound_mm - margin_mm;
  return slack_mm <= 0 || (p - s.centre_mm).squaredNorm() >= slack_mm * slack_mm;
}

LumenQuery VesselTree::QueryBranch(int branch, const Vec3& p) const {
  const int first = first_segment_[branch];
  const int count = static_cast<int>(spec_.branches[branch].points_mm.size()) - 1;
  LumenQuery best = QuerySegment(first, p);
  for (int s = first + 1; s < first + count; ++s) {
    const LumenQuery q = QuerySegment(s, p);
    if (q.margin_mm > best.margin_mm) best = q;
  }
  return best;
}

LumenQuery VesselTree::BestOf(int first, const int* others, int count, const Vec3& p) const {
  LumenQuery best = QuerySegment(first, p);
  for (int k = 0; k < count; ++k) {
    if (CannotBeat(others[k], p, best.margin_mm)) continue;
    const LumenQuery q = QuerySegment(others[k], p);
    if (q.margin_mm > best.margin_mm) best = q;
  }
  return best;
}

LumenQuery VesselTree::QueryNear(int segment, const Vec3& p) const {
  const std::vector<int>& near = segments_[segment].near;
  return BestOf(segment, near.data(), static_cast<int>(near.size()), p);
}

int VesselTree::CandidatesNear(int segment, const Vec3& centre_mm, const LumenQuery& at_centre,
                               double radius_mm, int capacity, int* out) const {
  // Within R of the centre the best margin is at least floor = m0 - L R, m0 the centre's
  // best: a tube's margin r(t(p)) - |p - axis(t(p))| is L-Lipschitz with L = 1 + its taper
  // |rb - ra| / |b - a|. Another tube's margin there is at most bound - |p - c| <=
  // bound - |centre - c| + R; where that is below the floor it can never win or tie. Kept:
  // |centre - c| <= bound + R - floor (1 nm of slack for round-off).
  const Segment& best = segments_[at_centre.segment];
  const double taper = std::abs(best.rb_mm - best.ra_mm) / (best.b_mm - best.a_mm).norm();
  const double floor_mm = at_centre.margin_mm - (1 + taper) * radius_mm - 1e-6;
  int count = 0;
  auto keep = [&](int s) {
    if (count < capacity) out[count] = s;
    ++count;
  };
  keep(segment);
  for (int n : segments_[segment].near) {
    const Segment& s = segments_[n];
    const double reach_mm = s.bound_mm + radius_mm - floor_mm;
    if (reach_mm < 0 || (centre_mm - s.centre_mm).squaredNorm() > reach_mm * reach_mm) continue;
    keep(n);
  }
  return count;
}

LumenQuery VesselTree::QueryCandidates(const int* candidates, int count, const Vec3& p) const {
  return BestOf(candidates[0], candidates + 1, count - 1, p);
}

LumenQuery VesselTree::Track(int segment, const Vec3& p, int max_hops) const {
  LumenQuery best = QueryNear(segment, p);
  for (int hop = 1; hop < max_hops && best.segment != segment; ++hop) {
    segment = best.segment;
    best = QueryNear(segment, p);
  }
  return best;
}

LumenQuery VesselTree::QueryGlobal(const Vec3& p) const {
  LumenQuery best;
  best.margin_mm = -1e300;
  for (int s = 0; s < static_cast<int>(segments_.size()); ++s) {
    if (best.segment >= 0 && CannotBeat(s, p, best.margin_mm)) continue;
    const LumenQuery q = QuerySegment(s, p);
    if (q.margin_mm > best.margin_mm) best = q;
  }
  return best;
}

int VesselTree::Hops(int from, int to, int limit) const {
  if (from == to) return 0;
  std::deque<std::pair<int, int>> queue = {{from, 0}};
  std::vector<char> seen(segments_.size(), 0);
  seen[from] = 1;
  while (!queue.empty()) {
    auto [s, d] = queue.front();
    queue.pop_front();
    if (d >= limit) continue;
    for (int n : segments_[s].neighbours) {
      if (seen[n]) continue;
      if (n == to) return d + 1;
      seen[n] = 1;
      queue.push_back({n, d + 1});
    }
  }
  return -1;
}

bool VesselTree::IsAncestorOrSelf(int ancestor, int branch) const {
  for (int b = branch; b >= 0; b = parents_[b]) {
    if (b == ancestor) return true;
  }
  return false;
}

void VesselTree::TubeBounds(bool reachable_only, Vec3* lo, Vec3* hi) const {
  *lo = Vec3::Constant(1e300);
  *hi = Vec3::Constant(-1e300);
  for (int branch = 0; branch < static_cast<int>(spec_.branches.size()); ++branch) {
    const BranchSpec& b = spec_.branches[branch];
    for (size_t k = 0; k < b.points_mm.size(); ++k) {
      if (reachable_only && !WireCanReach(branch, k)) continue;
      *lo = lo->cwiseMin(b.points_mm[k] - Vec3::Constant(b.radii_mm[k]));
      *hi = hi->cwiseMax(b.points_mm[k] + Vec3::Constant(b.radii_mm[k]));
    }
  }
}

void VesselTree::Bounds(Vec3* lo, Vec3* hi) const { TubeBounds(false, lo, hi); }

bool VesselTree::WireCanReach(int branch, size_t k) const {
  const BranchSpec& b = spec_.branches[branch];
  if (b.name != spec_.insertion.branch) return true;
  // Within one radius behind the insertion still counts: the tube around the entry point.
  return (b.points_mm[k] - spec_.insertion.point_mm).dot(spec_.insertion.direction) >=
         -b.radii_mm[k];
}

void VesselTree::ReachableBounds(Vec3* lo, Vec3* hi) const {
  TubeBounds(true, lo, hi);
  // The insertion point itself, should every point of its branch lie behind it.
  *lo = lo->cwiseMin(spec_.insertion.point_mm);
  *hi = hi->cwiseMax(spec_.insertion.point_mm);
}

double VesselTree::BranchLength(int branch) const {
  double length = 0;
  const auto& pts = spec_.branches[branch].points_mm;
  for (size_t k = 1; k < pts.size(); ++k) length += (pts[k] - pts[k - 1]).norm();
  return length;
}

Vec3 VesselTree::PointAlong(int branch, double s) const {
  const auto& pts = spec_.branches[branch].points_mm;
  if (s <= 0) return pts.front();
  for (size_t k = 1; k < pts.size(); ++k) {
    const double l = (pts[k] - pts[k - 1]).norm();
    if (s <= l) return pts[k - 1] + (s / l) * (pts[k] - pts[k - 1]);
    s -= l;
  }
  return pts.back();
}

}  // namespace gw::sim
