// RodState: everything about the wire that changes every step (the MuJoCo mjData side; the
// const model is WireModel + VesselTree). Indexed by material node / edge / vertex of the
// WireModel; only the first num_active nodes are simulated: nodes with s < inserted length
// are free, the next two (outside the body, on the introducer line) are Dirichlet boundary
// conditions that carry position, tangent and base twist. Nodes beyond are not simulated.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace gw::sim {

struct RodState {
  std::vector<Eigen::Vector3d> x_mm;    // node positions
  std::vector<Eigen::Vector3d> v_mm_s;  // node velocities
  std::vector<double> theta_rad;        // per edge: material angle from the reference frame
  std::vector<double> theta_rate_rad_s;
  std::vector<Eigen::Vector3d> d1;       // per edge: reference frame (time-parallel)
  std::vector<double> ref_twist_rad;     // per vertex: twist between reference frames
  std::vector<int> segment;              // per node: vessel segment it is tracked in
  std::vector<double> normal_force_n;    // per node: contact normal force (last step)
  std::vector<double> friction_force_n;  // per node: friction force magnitude (last step)
  int num_active = 0;                    // free nodes + 2 Dirichlet nodes
  double inserted_mm = 0;                // wire length past the insertion point
  double base_angle_rad = 0;             // commanded rotation at the base
  double time_s = 0;
  double base_force_n = 0;    // axial force the base exerts (push > 0)
  int newton_iterations = 0;  // over the last control step
};

}  // namespace gw::sim
