#include "sim_core/probes/steer_to_branch.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sim_core/probes/turn_then_push.h"

namespace gw::sim {
namespace {

// Chosen on porcine_liver_v2: with a look-ahead of 12 or 30 mm it reaches the end of all three
// veins; with 6 mm it aims too close and misses intermedia's ostium.
constexpr double kLookAheadMm = 12.0;    // how far along the route the tip is aimed
constexpr int kBendNode = 12;            // the free node ~12 mm behind the tip: the shaft's tangent
constexpr double kTurnGain = 0.15;       // the fraction of the bend error turned away per step
constexpr double kAlignedRad = 0.5;      // push at full speed below this bend error, creep above
constexpr double kStraightOnRad = 0.15;  // the route ahead this close to the shaft's axis
constexpr double kPushMmS = 5.0, kCreepMmS = 0.5, kPullBackMmS = 8.0;
constexpr int kStuckSteps = 20;      // steps without progress before pulling back ...
constexpr int kPullBackSteps = 8;    // ... for this many steps (8.5 mm at 7.5 Hz)
constexpr double kProgressMm = 0.5;  // what counts as progress
constexpr double kEndMm = 3.0;       // "at the end of the branch"

// The route from the insertion's branch to `branch`: the branches on the way (root first) and,
// for each, the arc length at which the next one leaves it.
struct Route {
  std::vector<int> branches;
  std::vector<double> start_mm;  // route arc length where each branch begins
  std::vector<double> leave_mm;  // arc length along each branch where the next one leaves
};

Route MakeRoute(const VesselTree& vessel, int branch) {
  Route r;
  for (int b = branch; b >= 0; b = vessel.parent_of(b)) r.branches.insert(r.branches.begin(), b);
  double start = 0;
  for (size_t i = 0; i < r.branches.size(); ++i) {
    const int b = r.branches[i];
    r.start_mm.push_back(start);
    if (i + 1 == r.branches.size()) {
      r.leave_mm.push_back(vessel.BranchLength(b));
      break;
    }
    const Vec3& child_start = vessel.branches()[r.branches[i + 1]].points_mm.front();
    const auto& points = vessel.branches()[b].points_mm;
    double s = 0, best_s = 0, best_d = 1e300;
    for (size_t k = 0; k < points.size(); ++k) {
      if (k > 0) s += (points[k] - points[k - 1]).norm();
      const double d = (points[k] - child_start).norm();
      if (d < best_d) best_d = d, best_s = s;
    }
    r.leave_mm.push_back(best_s);
    start += best_s;
  }
  return r;
}

// The tip's arc length along the route, or a value below every reachable one when the tip is
// off the route (a wrong branch is no progress). Past the point where the route leaves a
// branch counts as that point (up the IVC beyond the ostium is no progress).
double RouteProgress(const Route& r, const VesselTree& vessel, int tip_segment, const Vec3& tip) {
  const int b = vessel.segments()[tip_segment].branch;
  for (size_t i = 0; i < r.branches.size(); ++i) {
    if (r.branches[i] == b) {
      return r.start_mm[i] + std::min(DepthAlongBranch(vessel, tip_segment, tip), r.leave_mm[i]);
    }
  }
  return -1e9;
}

Vec3 RoutePoint(const Route& r, const VesselTree& vessel, double s_mm) {
  for (size_t i = 0; i + 1 < r.branches.size(); ++i) {
    if (s_mm < r.start_mm[i + 1]) return vessel.PointAlong(r.branches[i], s_mm - r.start_mm[i]);
  }
  return vessel.PointAlong(r.branches.back(), s_mm - r.start_mm.back());
}

}  // namespace

SteerToBranchResult SteerToBranch(Simulator& sim, int branch, int max_steps) {
  const VesselTree& vessel = sim.vessel();
  const Route route = MakeRoute(vessel, branch);
  const double route_end = route.start_mm.back() + route.leave_mm.back();
  const double h = sim.control_period_s();
  const ActionLimits& limits = sim.limits();
  SteerToBranchResult result;
  result.branch = branch;
  result.branch_length_mm = vessel.BranchLength(branch);
  double best_progress = RouteProgress(route, vessel, sim.state().segment[0], sim.output().tip_mm);
  int stuck = 0, pulling_back = 0;
  for (; result.steps < max_steps; ++result.steps) {
    const StepOutput& o = sim.output();
    const std::vector<Vec3>& x = o.shape_mm;  // free nodes, tip first
    const double progress = RouteProgress(route, vessel, sim.state().segment[0], o.tip_mm);
    if (o.tip_branch == branch) {
      result.entered = true;
      result.deepest_mm = std::max(result.deepest_mm, progress - route.start_mm.back());
    }
    if (progress > route_end - kEndMm) {
      result.reached_end = true;
      break;
    }
    if (progress > best_progress + kProgressMm) {
      best_progress = progress;
      stuck = 0;
    } else {
      ++stuck;
    }
    // Bend error: the signed angle, about the shaft's tangent, from the direction the tip's
    // bend points to the direction of the route ahead.
    const size_t bend_node = std::min<size_t>(kBendNode, x.size() - 1);
    const Vec3 shaft = (x[bend_node] - x[std::min(bend_node + 4, x.size() - 1)]).normalized();
    const auto across = [&](const Vec3& a) { return Vec3(a - a.dot(shaft) * shaft); };
    const Vec3 bend = across(x[0] - x[1]);
    const Vec3 ahead =
        RoutePoint(route, vessel, std::max(best_progress, 0.0) + kLookAheadMm) - x[bend_node];
    const Vec3 wanted = across(ahead);
    // Where the route runs straight ahead along the shaft, any bend direction will do.
    const bool straight_on = wanted.norm() < std::sin(kStraightOnRad) * ahead.norm();
    double error = 0;
    if (!straight_on && bend.norm() > 1e-6) {
      error = std::atan2(shaft.dot(bend.cross(wanted)), bend.dot(wanted));
    }
    double push = std::abs(error) < kAlignedRad ? kPushMmS : kCreepMmS;
    if (stuck > kStuckSteps && pulling_back == 0) pulling_back = kPullBackSteps;
    if (pulling_back > 0) {
      push = -kPullBackMmS;
      if (--pulling_back == 0) stuck = 0;
    }
    // A positive base rotation turns the tip the negative way about the insertion direction.
    const double rotation =
        std::clamp(-kTurnGain * error / h, -limits.max_rotation_rad_s, limits.max_rotation_rad_s);
    push = std::clamp(push, -limits.max_translation_mm_s, limits.max_translation_mm_s);
    const StepOutput& next = sim.Step(Action{rotation, push});
    result.max_contact_force_n = std::max(result.max_contact_force_n, next.max_contact_force_n);
    result.tip_path_mm.push_back(next.tip_mm);
  }
  return result;
}

double CentrelineShareWithin(const VesselTree& vessel, int branch,
                             const std::vector<Vec3>& points_mm, double radius_mm) {
  constexpr double kSampleMm = 0.5;
  const double length_mm = vessel.BranchLength(branch);
  const int samples = std::max(1, static_cast<int>(std::lround(length_mm / kSampleMm)));
  int within = 0;
  for (int k = 0; k < samples; ++k) {
    const Vec3 target = vessel.PointAlong(branch, (k + 0.5) * length_mm / samples);
    within += std::any_of(points_mm.begin(), points_mm.end(), [&](const Vec3& p) {
      return (p - target).squaredNorm() < radius_mm * radius_mm;
    });
  }
  return static_cast<double>(within) / samples;
}

std::vector<Vec3> ProbeReachedTipPoints(const gw::config::SimConfig& config,
                                        const VesselTree& vessel, double control_period_s,
                                        const ActionLimits& limits, int max_steps_per_branch,
                                        std::vector<std::string>* failed_branches) {
  std::vector<Vec3> reached;
  for (int b = 0; b < static_cast<int>(vessel.branches().size()); ++b) {
    if (!vessel.branches()[b].navigable) continue;
    Simulator sim(config, vessel, control_period_s, limits);
    try {
      const SteerToBranchResult r = SteerToBranch(sim, b, max_steps_per_branch);
      reached.insert(reached.end(), r.tip_path_mm.begin(), r.tip_path_mm.end());
    } catch (const SimulationError&) {
      if (failed_branches != nullptr) failed_branches->push_back(vessel.branches()[b].name);
    }
  }
  return reached;
}

}  // namespace gw::sim
