// What one backward-Euler sub-step is given: its parameters (time step, Rayleigh damping,
// contact stiffness, friction, Newton's limits), the Dirichlet target of the two outermost
// nodes, and external forces. Units: mm, s, N, rad.
#pragma once

#include <vector>

#include "sim_core/physics/rod_geometry.h"

namespace gw::sim {

struct StepParameters {
  double h_s = 0.0444;
  double rayleigh_mass = 0.1;       // alpha, 1/s
  double rayleigh_stiffness = 0.2;  // beta, s
  double contact_stiffness_n_mm = 5.0;
  double friction_coefficient = 0.1;
  double friction_smoothing_mm_s = 0.5;
  int max_newton_iterations = 8;
  // Substep() fails (state unchanged) if Newton ends short of the tolerance, so the caller
  // sub-divides; off, the last iterate is accepted when it is finite.
  bool require_convergence = false;
  double newton_step_tolerance = 1e-4;  // mm and rad: stop when the update is smaller
  bool contact = true;                  // off for free-space tests
};

// What the caller prescribes for the sub-step's end: the two Dirichlet nodes and the twist of
// the edge between them.
struct DirichletTarget {
  Vec3 x_outer_mm;   // node num_active - 1
  Vec3 x_inner_mm;   // node num_active - 2
  double theta_rad;  // edge num_active - 2
};

// An external force per node (tests: cantilever load, capstan tension).
struct ExternalForces {
  std::vector<Vec3> force_n;  // empty: none
};

}  // namespace gw::sim
