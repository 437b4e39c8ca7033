// The drive ramp (DriveLimits, AxisRamp): the manipulator's drive, whose speed follows the
// commanded speed no faster than an acceleration limit per axis. gw-manipulator's safety layer
// ramps every set-point it sends to the device this way (rule 9 of
// manipulator_agent/safety/safety_supervisor.h: by default 50 mm/s^2 and 30 rad/s^2), so on a
// bench a command reversing the translation from -10 to +10 mm/s takes 0.4 s, three control
// steps at 7.5 Hz. A simulator that trains a policy for that bench moves its base the same way.
//
// One axis over one control step, from speed v0 towards the command c with limit a > 0: the speed
// changes at a until it reaches c, at t* = |c - v0| / a, then stays at c. With s = sign(c - v0):
//   v(t) = v0 + s a t                                 for t <= t*
//   x(t) = v0 t + s a t^2 / 2                         for t <= t*
//   x(t) = v0 t* + s a t*^2 / 2 + c (t - t*)          for t >  t*
// a = 0 means no limit: the speed is c at once, x(t) = c t.
// This is the continuous form of the safety layer's ramp, which changes the set-point once per
// 10 ms tick: its staircase runs about half a tick (5 ms) ahead of this line, and the device's
// carriage follows the set-point with a lag of its own (its own acceleration limit, higher).
#pragma once

namespace gw::sim {

// The drive's acceleration limits; 0 on an axis: it reaches any speed at once.
struct DriveLimits {
  double max_translation_acceleration_mm_s2 = 0;
  double max_rotation_acceleration_rad_s2 = 0;

  bool ramps() const {
    return max_translation_acceleration_mm_s2 > 0 || max_rotation_acceleration_rad_s2 > 0;
  }
};

// The motion of one axis over one control step (the closed form above). Units are the axis's:
// mm and mm/s, or rad and rad/s.
class AxisRamp {
 public:
  // Throws std::invalid_argument if an argument is not finite or the acceleration is negative.
  AxisRamp(double start_speed, double target_speed, double max_acceleration);

  // Speed and displacement t_s seconds into the step (t_s >= 0).
  double SpeedAt(double t_s) const;
  double DisplacementAt(double t_s) const;

 private:
  double start_speed_, target_speed_, max_acceleration_;
  double reach_s_;  // t*: when the speed reaches the target (0 without a limit)
  double sign_;     // of target - start
};

}  // namespace gw::sim
