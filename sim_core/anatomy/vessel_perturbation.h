// A seeded perturbation of a vessel tree: the phantom a bench really has, against the model a
// policy trained on (the digital twin's geometry gap, idl/config/twin.proto).
//
// Per branch, in tree order (a parent before its children), one draw each of: a radius scale
// (1 + N(0, radius_scale_sd), clamped to [0.5, 1.5]) for the whole branch; and, except for the
// root (the vessel the wire enters through, which the introducer fixes), a length scale
// (1 + N(0, length_scale_sd), clamped the same) of the branch's centreline about its first
// point, and a turn of N(0, angle_sd_deg) about that point, around an axis perpendicular to
// the branch's first direction, uniform in azimuth. A child keeps where it leaves its parent:
// its first point follows the parent's nearest centreline point (and its offset from it,
// scaled with the parent's radius there), so a subtree moves with its parent, while each
// branch's own turn is drawn anew (turns do not compound down the tree). The insertion point
// follows its branch the same way, and its direction turns with it. The result satisfies every
// VesselTree invariant (else VesselError, naming the branch); with every sd 0 it is the input.
#pragma once

#include <cstdint>

#include "sim_core/anatomy/vessel_tree.h"

namespace gw::sim {

struct VesselPerturbation {
  double radius_scale_sd = 0;
  double angle_sd_deg = 0;
  double length_scale_sd = 0;
  uint64_t seed = 1;
};

VesselSpec PerturbVessel(const VesselSpec& spec, const VesselPerturbation& perturbation);

}  // namespace gw::sim
