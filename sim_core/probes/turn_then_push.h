// The simplest manoeuvre at the insertion, shared by `gw-sim sweep` and the ostium tests: turn
// the base to an angle at full rotation speed, then push straight on at a constant speed. It
// answers "from which base angle does a plain push get how deep into which branch", the first
// thing to check when a vessel model's junctions are in question.
#pragma once

#include <vector>

#include "sim_core/physics/simulator.h"

namespace gw::sim {

struct TurnThenPushResult {
  int first_branch_entered = -1;  // first branch other than the insertion's holding the tip
  int final_branch = -1;
  double final_depth_mm = 0;       // arc length along final_branch's centreline
  double max_contact_force_n = 0;  // over the push
  int entangled_steps = 0;
  std::vector<Vec3> tip_path_mm;  // one point per push step
};

// Runs on a simulator fresh from construction or Reset(); throws SimulationError as Step does.
TurnThenPushResult TurnThenPush(Simulator& sim, double base_angle_rad, double push_mm,
                                double push_speed_mm_s);

// Arc length along its branch's centreline of the point of `segment` closest to p.
double DepthAlongBranch(const VesselTree& vessel, int segment, const Vec3& p_mm);

}  // namespace gw::sim
