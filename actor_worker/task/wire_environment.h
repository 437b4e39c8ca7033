// WireEnvironment: the guidewire as the navigation task sees it, whatever drives it: the
// simulator now (sim_wire_environment.h), the testbench (tracker + manipulator) later.
// A frame is what one control step produces: the tracking points on the image plane relative
// to the insertion point (tip first, 1 mm apart), the tip in 3-D (the reward's achieved goal;
// on the testbench its best estimate), the branch holding the tip, and the entanglement flag.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <vector>

#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/control/action.h"

namespace gw::actor {

// The backend cannot go on with this episode (the simulator's solve failed, the bench lost its
// wire): the episode is discarded, the environment reset.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WireFrame {
  double t_s = 0;                                  // time since the episode started
  std::vector<Eigen::Vector2d> tracking_image_mm;  // (x, z) rel. insertion, tip first, 1 mm apart
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();
  int tip_branch = -1;
  bool entangled = false;
  double inserted_mm = 0;     // wire length past the insertion point
  double base_angle_rad = 0;  // accumulated base rotation since the reset
};

class WireEnvironment {
 public:
  virtual ~WireEnvironment() = default;
  virtual const gw::sim::VesselTree& vessel() const = 0;
  // Image-plane (x, z) of a world point, relative to the insertion point (mm).
  virtual Eigen::Vector2d ProjectToImage(const Eigen::Vector3d& p_world_mm) const = 0;
  // Depth of a world point along the viewing axis, relative to the insertion point (mm): what
  // one projection cannot show (the task's observe_depth diagnosis).
  virtual double DepthOf(const Eigen::Vector3d& p_world_mm) const = 0;
  virtual gw::sim::ActionLimits limits() const = 0;
  virtual double control_period_s() const = 0;
  virtual const WireFrame& Reset() = 0;
  // One control step with a physical action. Throws EnvironmentError if the backend cannot go
  // on (the episode is then discarded).
  virtual const WireFrame& Step(const gw::sim::Action& action) = 0;
};

}  // namespace gw::actor
