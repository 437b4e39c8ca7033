// Action: what a controller commands at the wire's base in one control step, and the limits it
// is clamped to (the paper's: rotation +-6.28 rad/s, translation +-10 mm/s). Shared by every
// backend that moves a wire, the simulator and the testbench's manipulator alike, so it depends
// on nothing.
#pragma once

namespace gw::sim {

struct Action {
  double rotation_rad_s = 0;
  double translation_mm_s = 0;
};

struct ActionLimits {
  double max_rotation_rad_s = 6.28;
  double max_translation_mm_s = 10.0;
};

}  // namespace gw::sim
