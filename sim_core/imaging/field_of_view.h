// Whether a C-arm sees the whole task: every tube the wire can reach (VesselTree::WireCanReach),
// with a margin, inside the detector. A tip outside the frame cannot be tracked, so a task that
// lets the wire leave the view is refused (MakeSimNavigationTask, the testbench) rather than
// trained on points the bench could never deliver: with the check passed, every point the
// simulated tracker reports lies inside the frame by construction, since the wire stays in the
// lumen.
#pragma once

#include <string>
#include <vector>

#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/imaging/carm.h"

namespace gw::sim {

struct FieldOfViewReport {
  struct Outside {
    std::string branch;
    bool navigable = false;
    Vec3 point_mm = Vec3::Zero();  // the worst centreline point of the branch
    double beyond_edge_mm = 0;     // how far its tube and margin reach past the frame's edge
  };
  std::vector<Outside> outside;         // one entry per branch that leaves the view
  double field_of_view_mm[2] = {0, 0};  // width and height at the isocentre
  // The smallest distance from a reachable tube to the frame's edge (mm at the isocentre scale;
  // negative when a tube leaves the frame).
  double clearance_mm = 0;
  bool ok() const { return outside.empty(); }
  // One line per branch outside, naming the branch, the point and what to change.
  std::vector<std::string> Problems(const std::string& prefix) const;
};

// What a task keeps free between every reachable tube and the frame's edge (isocentre mm): the
// tracker refuses a tip within a wire diameter (0.9 mm) of the edge, a real C-arm is positioned
// by hand to a few millimetres, and the wire presses up to a few tenths of a millimetre into the
// wall.
constexpr double kTaskViewMarginMm = 5.0;

// margin_mm: kept free between every reachable tube and the frame's edge (isocentre scale).
FieldOfViewReport CheckFieldOfView(const CArm& carm, const VesselTree& vessel, double margin_mm);

}  // namespace gw::sim
