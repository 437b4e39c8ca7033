// A reachability probe: a scripted controller with full 3-D knowledge (the wire's shape and
// the vessel's centrelines, which no policy sees) that steers the tip along the route from the
// insertion to the end of one branch. It turns the base until the angled tip's bend points at
// the route 12 mm ahead, pushes while it does, and pulls back a little when the tip has made no
// progress for a while.
//
// What it reaches, the wire can reach in this vessel model and physics; where it stops short,
// the model is the first suspect, not a learner (it found the IVC's wall standing inside vena
// hepatica intermedia's lumen, which stopped every wire 23.6 mm in). It is a lower bound only:
// it has no strategy for side branches that leave on the inner side of the turn the wire has
// just taken, which the pushed wire passes pressed to the outer wall (5 of the 6 side branches
// of porcine_liver_v2 it never enters leave within 80 deg of the inner side; the same branch
// on a straight trunk it enters from every side, and pulling back with the bend turned
// towards the branch does not get in either). `gw-sim reach` runs it for every navigable
// branch.
#pragma once

#include <string>
#include <vector>

#include "sim_core/physics/simulator.h"

namespace gw::sim {

struct SteerToBranchResult {
  int branch = -1;
  bool entered = false;   // the tip was in `branch` at some step
  double deepest_mm = 0;  // the deepest arc length along `branch` the tip reached
  double branch_length_mm = 0;
  bool reached_end = false;  // within 3 mm of the branch's end
  int steps = 0;
  double max_contact_force_n = 0;
  std::vector<Vec3> tip_path_mm;  // one point per control step
};

// Runs on a simulator fresh from construction or Reset(), for at most max_steps control steps,
// and stops at the end of the branch. Throws SimulationError as Step does.
SteerToBranchResult SteerToBranch(Simulator& sim, int branch, int max_steps);

// The share of `branch`'s centreline (by arc length, sampled every 0.5 mm) within radius_mm of
// at least one of `points_mm`: with the tip positions the probe reached and the task's success
// radius, the share of that branch's targets (drawn uniformly along it) a policy can reach.
double CentrelineShareWithin(const VesselTree& vessel, int branch,
                             const std::vector<Vec3>& points_mm, double radius_mm);

// The probe steered into every navigable branch of `vessel`, one fresh simulator each (as
// `gw-sim reach` runs it): every tip position it reached. A target within the task's success
// radius of one of them is "probe-reachable" (gw-eval splits its success by that). A branch
// whose simulation fails adds no points and its name to *failed_branches (when given): the
// set can only come out smaller, so a split never counts a target reachable by mistake.
std::vector<Vec3> ProbeReachedTipPoints(const gw::config::SimConfig& config,
                                        const VesselTree& vessel, double control_period_s,
                                        const ActionLimits& limits, int max_steps_per_branch,
                                        std::vector<std::string>* failed_branches = nullptr);

}  // namespace gw::sim
