#include "sim_core/probes/turn_then_push.h"

#include <algorithm>
#include <cmath>

namespace gw::sim {

TurnThenPushResult TurnThenPush(Simulator& sim, double base_angle_rad, double push_mm,
                                double push_speed_mm_s) {
  const double period_s = sim.control_period_s();
  const double max_rate = sim.limits().max_rotation_rad_s;
  while (std::abs(base_angle_rad - sim.state().base_angle_rad) > 1e-9) {
    const double rate = (base_angle_rad - sim.state().base_angle_rad) / period_s;
    sim.Step(Action{std::clamp(rate, -max_rate, max_rate), 0});
  }
  const VesselTree& vessel = sim.vessel();
  const int root = vessel.BranchIndex(vessel.insertion().branch);
  const int push_steps = static_cast<int>(std::ceil(push_mm / (push_speed_mm_s * period_s)));
  TurnThenPushResult result;
  for (int k = 0; k < push_steps; ++k) {
    const StepOutput& o = sim.Step(Action{0, push_speed_mm_s});
    if (result.first_branch_entered < 0 && o.tip_branch != root) {
      result.first_branch_entered = o.tip_branch;
    }
    result.max_contact_force_n = std::max(result.max_contact_force_n, o.max_contact_force_n);
    result.entangled_steps += o.signals.entangled;
    result.tip_path_mm.push_back(o.tip_mm);
  }
  result.final_branch = sim.output().tip_branch;
  result.final_depth_mm = DepthAlongBranch(vessel, sim.state().segment[0], sim.output().tip_mm);
  return result;
}

double DepthAlongBranch(const VesselTree& vessel, int segment, const Vec3& p_mm) {
  const Segment& seg = vessel.segments()[segment];
  const auto& points = vessel.branches()[seg.branch].points_mm;
  double depth = 0;
  for (int k = 0; k < seg.index; ++k) depth += (points[k + 1] - points[k]).norm();
  const Vec3 ab = seg.b_mm - seg.a_mm;
  return depth + ab.norm() * std::clamp((p_mm - seg.a_mm).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
}

}  // namespace gw::sim
