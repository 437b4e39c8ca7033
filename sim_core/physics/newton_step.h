// The Newton step: one backward-Euler sub-step of the wire, minimising the incremental
// potential
//   Phi(q) = 1/2 |x - x_n - h v_n|^2_M / h^2 + alpha/(2h) |x - x_n|^2_M     (inertia, mass damping)
//          + E_elastic(q) + beta/(2h) |r(q) - r(q_n)|^2                     (stiffness damping)
//          + E_contact(x) + D_friction(x)
// over the free DOFs by Newton's method with a Gauss-Newton Hessian and a line search that
// interpolates the energy along the step; trial energies transport the twist frames to the
// trial positions, so the energy searched is the one whose gradient gave the direction.
//
// The pipeline, one file per stage:
//   rod_energy.h   E_elastic = 1/2 |r(q)|^2: the residuals r and their Jacobians, plus the
//                  lateral stiffness of edges in tension
//   contact.h      E_contact and D_friction: penalty on the signed gap, lagged smoothed Coulomb
//   newton_step.h  inertia, damping, external forces, and the Newton / line-search loop
//   band_system.h  the banded Hessian, gradient and energy they assemble, and its solve
// The stiffness damping reuses the elastic residuals, so to first order it is Rayleigh's
// C = alpha M + beta K as BeamAdapter applies it (defaults 0.1 M + 0.2 K), and like
// BeamAdapter's corotational beams it damps strain rates only: a rigid motion or turn of the
// wire is not damped. All buffers are sized at construction; Substep() does not allocate.
#pragma once

#include <vector>

#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/physics/band_system.h"
#include "sim_core/physics/contact.h"
#include "sim_core/physics/rod_energy.h"
#include "sim_core/physics/rod_state.h"
#include "sim_core/physics/step_parameters.h"
#include "sim_core/physics/wire_model.h"

namespace gw::sim {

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
  // Which twist frames the evaluation at x_trial_ uses: the state's (an iterate, whose frames
  // the state holds) or the state's transported to x_trial_ (a line-search trial).
  enum class Frames { kState, kTransported };
  double Evaluate(Mode mode, Frames frames, const StepParameters& p, const ExternalForces& external,
                  const RodState& state, bool with_dynamics);
  void RecordDampingReference(const RodState& state);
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
  LumenCandidates candidates_;    // per node, the tubes its contact query can return
  std::vector<EdgeFrame> edges_;  // ElasticResiduals' scratch
  // The elastic residuals r(q_n) at the start of the sub-step, in ElasticResiduals' order.
  std::vector<double> damping_start_;
  double damping_weight_ = 0;
  int last_iterations_ = 0;
  bool last_converged_ = false;
  // Minimise's last result is the state system_ was last evaluated at, in full.
  bool system_at_result_ = false;
  // ... and that was the last Substep's, so BaseForce need not evaluate it again.
  bool base_force_ready_ = false;
};

}  // namespace gw::sim
