// One backward-Euler sub-step of the wire: minimise the incremental potential
//   Phi(q) = 1/2 |x - x_n - h v_n|^2_M / h^2 + alpha/(2h) |x - x_n|^2_M     (inertia, mass damping)
//          + E_elastic(q) + beta/(2h) |r(q) - r(q_n)|^2                     (stiffness damping)
//          + E_contact(x) + D_friction(x)
// over the free DOFs by Newton's method with a Gauss-Newton Hessian (plus the lateral stiffness
// of edges in tension) and a line search that interpolates the energy along the step; trial
// energies transport the twist frames to the trial positions, so the energy searched is the
// one whose gradient gave the direction. r is the vector of elastic residuals (strains scaled so
// that E_elastic = 1/2 |r|^2), so to first order the damping is Rayleigh's C = alpha M + beta K
// as BeamAdapter applies it (defaults 0.1 M + 0.2 K), and like BeamAdapter's corotational beams
// it damps strain rates only: a rigid motion or turn of the wire is not damped. Contact: penalty
// 1/2 k g^2 on the signed gap g = lumen margin - contact radius (< 0 when the wire presses into the
// wall), each node tested only against its tracked vessel segment and the segments within two hops
// of it (VesselTree::QueryNear). Friction: smoothed Coulomb with the normal force and the tangent
// plane lagged from the start of the sub-step (IPC, Li et al. 2020), mu = 0.1. All buffers are
// sized at construction; Substep() does not allocate.
#pragma once

#include <vector>

#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/physics/band_system.h"
#include "sim_core/physics/rod_state.h"
#include "sim_core/physics/wire_model.h"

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

class RodStepper {
 public:
  RodStepper(const WireModel& model, const VesselTree* vessel,
             LinearSolverKind solver = LinearSolverKind::kLapackBand);

  // Advances `state` by one sub-step. Returns false (state unchanged) if Newton could not
  // produce a finite, energy-decreasing solution; the caller then sub-divides.
  bool Substep(const StepParameters& p, const DirichletTarget& target,
               const ExternalForces& external, RodState* state);
  // Axial force the base exerts on the wire (push > 0) at the end of the last successful
  // Substep(), which must be the stepper's most recent call: once per control step suffices.
  double BaseForce(const StepParameters& p, const ExternalForces& external, const RodState& state);
  // Static equilibrium with the Dirichlet nodes where they are (inertia and damping off),
  // up to `iterations` Newton steps: for tests against closed forms.
  bool SolveStatic(const StepParameters& p, const ExternalForces& external, int iterations,
                   RodState* state);

  // Total elastic energy of a state (for tests: rest shape has zero energy).
  double ElasticEnergy(const RodState& state);
  // Elastic energy and its gradient over all 4 num_active - 1 DOFs (J^T r), for the
  // finite-difference checks of the Jacobians.
  double ElasticGradient(const RodState& state, std::vector<double>* gradient,
                         std::vector<double>* gauss_newton_hessian = nullptr);
  int last_iterations() const { return last_iterations_; }

 private:
  enum class Mode { kEnergy, kFull };
  double Evaluate(Mode mode, const StepParameters& p, const ExternalForces& external,
                  const RodState& state, bool with_dynamics);
  void RecordDampingReference(const RodState& state);
  template <class Emit>
  void ElasticResiduals(int n, const std::vector<Vec3>& x, const std::vector<double>& theta,
                        const std::vector<Vec3>& d1, const std::vector<double>& ref_twist,
                        bool jacobian, Emit&& emit) const;
  // Frames of the state (at x_before_) parallel-transported to x_trial_, into *_trial_.
  void TransportFrames(const RodState& state);
  bool Minimise(const StepParameters& p, const ExternalForces& external, bool with_dynamics,
                int iterations, RodState* state);

  const WireModel& model_;
  const VesselTree* vessel_;
  BandSystem system_;
  BandSystem base_;  // constant Hessian part of a sub-step (inertia)
  std::vector<double> dq_;
  // Trial and start-of-sub-step copies.
  std::vector<Vec3> x_trial_, x_n_, x_tilde_, x_before_;
  std::vector<double> theta_trial_, theta_n_, theta_tilde_, theta_before_;
  std::vector<Vec3> d1_n_, d1_trial_;
  std::vector<double> ref_twist_trial_;
  std::vector<double> ref_twist_n_;
  std::vector<double> lambda_n_;  // lagged contact normal force per node
  std::vector<Vec3> normal_n_;    // lagged contact normal per node
  // The elastic residuals r(q_n) at the start of the sub-step, in ElasticResiduals' order.
  std::vector<double> damping_start_;
  double damping_weight_ = 0;
  int last_iterations_ = 0;
  bool last_converged_ = false;
};

}  // namespace gw::sim
