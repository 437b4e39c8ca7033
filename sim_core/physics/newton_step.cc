#include "sim_core/physics/newton_step.h"

#include <algorithm>
#include <cmath>

#include "sim_core/physics/contact.h"
#include "sim_core/physics/rod_energy.h"
#include "sim_core/physics/rod_geometry.h"

namespace gw::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

RodStepper::RodStepper(const WireModel& model, const VesselTree* vessel, LinearSolverKind solver)
    : model_(model),
      vessel_(vessel),
      system_(4 * model.num_nodes(), solver),
      base_(4 * model.num_nodes()),
      dq_(4 * model.num_nodes(), 0.0),
      x_trial_(model.num_nodes()),
      x_n_(model.num_nodes()),
      x_tilde_(model.num_nodes()),
      x_before_(model.num_nodes()),
      theta_trial_(model.num_nodes()),
      theta_n_(model.num_nodes()),
      theta_tilde_(model.num_nodes()),
      theta_before_(model.num_nodes()),
      d1_n_(model.num_nodes()),
      d1_trial_(model.num_nodes()),
      ref_twist_trial_(model.num_nodes(), 0.0),
      ref_twist_n_(model.num_nodes()),
      lambda_n_(model.num_nodes(), 0.0),
      normal_n_(model.num_nodes(), Vec3::Zero()),
      candidates_(model.num_nodes()),
      edges_(model.num_nodes()),
      damping_start_(6 * model.num_nodes(), 0.0) {}

double RodStepper::ElasticEnergy(const RodState& state) {
  double energy = 0;
  ElasticResiduals(model_, state.num_active, state.x_mm, state.theta_rad, state.d1,
                   state.ref_twist_rad, false, &edges_,
                   [&](int rows, int, const int*, const double*, const double* r) {
                     for (int a = 0; a < rows; ++a) energy += 0.5 * r[a] * r[a];
                   });
  return energy;
}

double RodStepper::ElasticGradient(const RodState& state, std::vector<double>* gradient,
                                   std::vector<double>* hessian) {
  const int dofs_total = 4 * state.num_active - 1;
  gradient->assign(dofs_total, 0.0);
  if (hessian) hessian->assign(static_cast<size_t>(dofs_total) * dofs_total, 0.0);
  double energy = 0;
  ElasticResiduals(model_, state.num_active, state.x_mm, state.theta_rad, state.d1,
                   state.ref_twist_rad, true, &edges_,
                   [&](int rows, int k, const int* dofs, const double* J, const double* r) {
                     for (int a = 0; a < rows; ++a) energy += 0.5 * r[a] * r[a];
                     for (int c = 0; c < k; ++c) {
                       for (int a = 0; a < rows; ++a) (*gradient)[dofs[c]] += J[a * k + c] * r[a];
                       if (!hessian) continue;
                       for (int e = 0; e < k; ++e) {
                         double h = 0;
                         for (int a = 0; a < rows; ++a) h += J[a * k + c] * J[a * k + e];
                         (*hessian)[static_cast<size_t>(dofs[c]) * dofs_total + dofs[e]] += h;
                       }
                     }
                   });
  return energy;
}

void RodStepper::RecordDampingReference(const RodState& state) {
  int row = 0;
  ElasticResiduals(model_, state.num_active, x_n_, theta_n_, state.d1, state.ref_twist_rad, false,
                   &edges_, [&](int rows, int, const int*, const double*, const double* r) {
                     for (int a = 0; a < rows; ++a) damping_start_[row++] = r[a];
                   });
}

double RodStepper::Evaluate(Mode mode, Frames frames, const StepParameters& p,
                            const ExternalForces& external, const RodState& state,
                            bool with_dynamics) {
  const int n = state.num_active;
  const int free_nodes = n - 2;
  const bool full = mode == Mode::kFull;
  system_.Reset(4 * free_nodes, 4 * n - 1);
  if (full && with_dynamics) system_.CopyHessianFrom(base_);

  // At an iterate the state's frames belong to x_trial_; in a line search they are first
  // transported to the trial positions, so the energy searched is the one whose gradient
  // the Newton direction came from.
  const bool transported = frames == Frames::kTransported;
  if (transported) TransportFrames(state);
  const std::vector<Vec3>& d1s = transported ? d1_trial_ : state.d1;
  const std::vector<double>& twists = transported ? ref_twist_trial_ : state.ref_twist_rad;
  // Stiffness damping beta/(2h) |r(q) - r(q_n)|^2 on the same residuals: a damping of strain
  // rates, so it resists deforming the wire and never moving or turning it rigidly. (Damping
  // the residuals linearised at q_n, beta/(2h) |J_n dq|^2, does resist finite rotations: with
  // the near-inextensible EA, turning the angled tip by 0.1 rad per sub-step lagged the tip
  // seconds behind the base, measured.) Both terms share J, so one residual carries them:
  // J' = c J and r' = (r + s^2 (r - r_n)) / c with c^2 = 1 + s^2 give the gradient
  // J^T (r + s^2 (r - r_n)) and the Gauss-Newton Hessian (1 + s^2) J^T J; the energy is
  // corrected to 1/2 |r|^2 + s^2/2 |r - r_n|^2.
  const bool damped = with_dynamics && damping_weight_ > 0;
  const double s2 = damped ? damping_weight_ : 0.0;
  const double c = std::sqrt(1 + s2);
  int row = 0;
  ElasticResiduals(model_, n, x_trial_, theta_trial_, d1s, twists, full, &edges_,
                   [&](int rows, int k, const int* dofs, const double* J, const double* r) {
                     double e = 0;
                     double rc[BandSystem::kMaxResidualRows];
                     for (int a = 0; a < rows; ++a) {
                       const double dr = damped ? r[a] - damping_start_[row + a] : 0.0;
                       e += 0.5 * r[a] * r[a] + 0.5 * s2 * dr * dr;
                       rc[a] = (r[a] + s2 * dr) / c;
                     }
                     row += rows;
                     if (!full) {
                       system_.AddEnergy(e);
                       return;
                     }
                     if (!damped) {
                       system_.AddResidual(rows, k, dofs, J, r);
                       return;
                     }
                     double Jc[BandSystem::kMaxResidualRows * BandSystem::kMaxResidualDofs];
                     for (int a = 0; a < rows * k; ++a) Jc[a] = c * J[a];
                     system_.AddResidual(rows, k, dofs, Jc, rc);
                     double added = 0;
                     for (int a = 0; a < rows; ++a) added += 0.5 * rc[a] * rc[a];
                     system_.AddEnergy(e - added);
                   });

  if (full) AddTensionStiffness(model_, n, x_trial_, &system_);

  if (with_dynamics) {
    const double h = p.h_s;
    for (int i = 0; i < free_nodes; ++i) {
      const double m = model_.mass[i];
      const Vec3 g = (m / (h * h)) * (x_trial_[i] - x_tilde_[i]) +
                     (p.rayleigh_mass * m / h) * (x_trial_[i] - x_n_[i]);
      const double e = 0.5 * (m / (h * h)) * (x_trial_[i] - x_tilde_[i]).squaredNorm() +
                       0.5 * (p.rayleigh_mass * m / h) * (x_trial_[i] - x_n_[i]).squaredNorm();
      for (int a = 0; a < 3; ++a) system_.AddDiagonal(4 * i + a, 0.0, g[a], a == 0 ? e : 0.0);
      const double inertia = model_.twist_inertia[i];
      const double dt = theta_trial_[i] - theta_tilde_[i];
      const double dn = theta_trial_[i] - theta_n_[i];
      system_.AddDiagonal(
          4 * i + 3, 0.0, (inertia / (h * h)) * dt + (p.rayleigh_mass * inertia / h) * dn,
          0.5 * (inertia / (h * h)) * dt * dt + 0.5 * (p.rayleigh_mass * inertia / h) * dn * dn);
    }
  }

  if (p.contact && vessel_) {
    AddContactAndFriction(full, with_dynamics, p, model_, *vessel_, state.segment, x_trial_, x_n_,
                          lambda_n_, normal_n_, candidates_, free_nodes, &system_);
  }

  if (!external.force_n.empty()) {
    const double zero[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < free_nodes; ++i) {
      const Vec3& f = external.force_n[i];
      if (f.isZero()) continue;
      const double g[3] = {-f.x(), -f.y(), -f.z()};
      system_.AddNodeBlock(i, zero, g, -f.dot(x_trial_[i]));
    }
  }
  return system_.energy();
}

void RodStepper::TransportFrames(const RodState& state) {
  const int n = state.num_active;
  for (int j = 0; j + 1 < n; ++j) {
    if (j + 2 >= n) {  // the edge between the Dirichlet nodes keeps the introducer frame
      d1_trial_[j] = state.d1[j];
      continue;
    }
    const Vec3 t_old = (x_before_[j + 1] - x_before_[j]).normalized();
    const Vec3 t_new = (x_trial_[j + 1] - x_trial_[j]).normalized();
    Vec3 d1 = ParallelTransport(t_old, t_new, state.d1[j]);
    d1 -= d1.dot(t_new) * t_new;
    d1_trial_[j] = d1.normalized();
  }
  ref_twist_trial_[0] = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 t0 = (x_trial_[i] - x_trial_[i - 1]).normalized();
    const Vec3 t1 = (x_trial_[i + 1] - x_trial_[i]).normalized();
    // Unwrapped against the state's value: the angle itself lies in (-pi, pi], but the twist
    // energy must not jump by 2 pi when a sharply bent vertex carries it across +-pi.
    const double fresh = ReferenceTwist(t0, t1, d1_trial_[i - 1], d1_trial_[i]);
    ref_twist_trial_[i] =
        state.ref_twist_rad[i] + std::remainder(fresh - state.ref_twist_rad[i], 2 * kPi);
  }
}

bool RodStepper::Minimise(const StepParameters& p, const ExternalForces& external,
                          bool with_dynamics, int iterations, RodState* state) {
  const int n = state->num_active;
  const int free_nodes = n - 2;
  const int num_free = 4 * free_nodes;
  std::copy(state->x_mm.begin(), state->x_mm.begin() + n, x_trial_.begin());
  std::copy(state->theta_rad.begin(), state->theta_rad.begin() + n - 1, theta_trial_.begin());
  last_iterations_ = 0;
  last_converged_ = false;
  // Whether system_ holds the full evaluation at x_trial_ with the state's frames. The line
  // search's first trial (alpha = 1, accepted in nearly every iteration) is evaluated in
  // full, so once accepted it is the next iteration's system, not assembled a second time.
  bool full_at_trial = false;
  system_at_result_ = false;
  for (int it = 0; it < iterations; ++it) {
    const double e0 =
        full_at_trial ? system_.energy()
                      : Evaluate(Mode::kFull, Frames::kState, p, external, *state, with_dynamics);
    full_at_trial = true;
    if (!std::isfinite(e0)) return false;
    if (!system_.Solve(&dq_)) return false;
    double slope = 0, step = 0;
    for (int d = 0; d < num_free; ++d) {
      slope += system_.gradient()[d] * dq_[d];
      step = std::max(step, std::abs(dq_[d]));
    }
    if (!std::isfinite(step)) return false;
    ++last_iterations_;
    // Converged enough to accept: the last Newton step is within 10x the tolerance (a
    // jammed, unconverged state moves by ~0.1-1 mm per iteration).
    last_converged_ = step < 10 * p.newton_step_tolerance;
    if (step < p.newton_step_tolerance) break;  // already converged
    std::copy(x_trial_.begin(), x_trial_.begin() + n, x_before_.begin());
    std::copy(theta_trial_.begin(), theta_trial_.begin() + n - 1, theta_before_.begin());
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 14; ++ls) {
      for (int i = 0; i < free_nodes; ++i) {
        for (int a = 0; a < 3; ++a) x_trial_[i][a] = x_before_[i][a] + alpha * dq_[4 * i + a];
        theta_trial_[i] = theta_before_[i] + alpha * dq_[4 * i + 3];
      }
      const double e1 = Evaluate(ls == 0 ? Mode::kFull : Mode::kEnergy, Frames::kTransported, p,
                                 external, *state, with_dynamics);
      full_at_trial = false;
      if (std::isfinite(e1) && e1 <= e0 + 1e-4 * alpha * slope) {
        accepted = true;
        full_at_trial = ls == 0;
        break;
      }
      // Minimum of the quadratic through e0, slope and e1, kept within [0.1, 0.5] alpha.
      const double curvature = e1 - e0 - alpha * slope;
      const double next = std::isfinite(e1) && curvature > 0
                              ? -slope * alpha * alpha / (2 * curvature)
                              : 0.5 * alpha;
      alpha = std::clamp(next, 0.1 * alpha, 0.5 * alpha);
    }
    if (!accepted) {
      std::copy(x_before_.begin(), x_before_.begin() + n, x_trial_.begin());
      std::copy(theta_before_.begin(), theta_before_.begin() + n - 1, theta_trial_.begin());
      // No decrease along a Newton direction: at the floating-point floor of a minimum that
      // is convergence; anywhere else it is a failure the caller must see.
      if (step * 1e-3 < p.newton_step_tolerance) break;
      return false;
    }
    // The accepted trial's frames (transported in its evaluation) become the state's.
    std::copy(d1_trial_.begin(), d1_trial_.begin() + n - 1, state->d1.begin());
    std::copy(ref_twist_trial_.begin(), ref_twist_trial_.begin() + n, state->ref_twist_rad.begin());
    if (alpha * step < p.newton_step_tolerance) break;
  }
  std::copy(x_trial_.begin(), x_trial_.begin() + n, state->x_mm.begin());
  std::copy(theta_trial_.begin(), theta_trial_.begin() + n - 1, state->theta_rad.begin());
  system_at_result_ = full_at_trial;
  return true;
}

bool RodStepper::Substep(const StepParameters& p, const DirichletTarget& target,
                         const ExternalForces& external, RodState* state) {
  const int n = state->num_active;
  const double h = p.h_s;
  // Start-of-sub-step copies (the state itself is only written on success).
  std::copy(state->x_mm.begin(), state->x_mm.begin() + n, x_n_.begin());
  std::copy(state->theta_rad.begin(), state->theta_rad.begin() + n - 1, theta_n_.begin());
  for (int i = 0; i < n; ++i) x_tilde_[i] = x_n_[i] + h * state->v_mm_s[i];
  for (int j = 0; j + 1 < n; ++j) theta_tilde_[j] = theta_n_[j] + h * state->theta_rate_rad_s[j];

  // Lagged contact normals and forces for friction.
  const int free_nodes = n - 2;
  LagContact(p, model_, vessel_, state->segment, x_n_, free_nodes, &lambda_n_, &normal_n_,
             &candidates_);

  // Constant Hessian part: the inertia diagonal. The stiffness damping is evaluated per
  // iterate, against the residuals at the start of the sub-step.
  damping_weight_ = p.rayleigh_stiffness / h;
  RecordDampingReference(*state);
  base_.Reset(4 * free_nodes, 4 * n - 1);
  for (int i = 0; i < free_nodes; ++i) {
    const double m = model_.mass[i];
    const double hm = m / (h * h) + p.rayleigh_mass * m / h;
    for (int a = 0; a < 3; ++a) base_.AddDiagonal(4 * i + a, hm, 0, 0);
    const double inertia = model_.twist_inertia[i];
    base_.AddDiagonal(4 * i + 3, inertia / (h * h) + p.rayleigh_mass * inertia / h, 0, 0);
  }

  // What a failure must restore besides x_n_ / theta_n_: the frames Minimise transports.
  std::copy(state->d1.begin(), state->d1.begin() + n - 1, d1_n_.begin());
  std::copy(state->ref_twist_rad.begin(), state->ref_twist_rad.begin() + n, ref_twist_n_.begin());
  state->x_mm[n - 1] = target.x_outer_mm;
  state->x_mm[n - 2] = target.x_inner_mm;
  state->theta_rad[n - 2] = target.theta_rad;
  {
    // Newton starts from the inertial prediction x_n + h v_n (frames transported there), not
    // from x_n: a moving wire is then a few iterations from the minimum, not a whole motion
    // (sim_bench, random actions: 17 Newton iterations per control step instead of 31).
    std::copy(state->x_mm.begin(), state->x_mm.begin() + n, x_before_.begin());
    std::copy(state->x_mm.begin(), state->x_mm.begin() + n, x_trial_.begin());
    for (int i = 0; i < free_nodes; ++i) x_trial_[i] = x_tilde_[i];
    TransportFrames(*state);
    for (int i = 0; i < free_nodes; ++i) {
      state->x_mm[i] = x_tilde_[i];
      state->theta_rad[i] = theta_tilde_[i];
    }
    std::copy(d1_trial_.begin(), d1_trial_.begin() + n - 1, state->d1.begin());
    std::copy(ref_twist_trial_.begin(), ref_twist_trial_.begin() + n, state->ref_twist_rad.begin());
  }

  base_force_ready_ = false;
  const bool ok = Minimise(p, external, true, p.max_newton_iterations, state);
  bool finite = ok;
  for (int i = 0; ok && i < n; ++i) finite = finite && state->x_mm[i].allFinite();
  // Out of iterations short of the tolerance: a failure too when the caller can still
  // sub-divide (a wire jammed in a loop otherwise keeps an unconverged, penetrating state).
  if (!finite || (p.require_convergence && !last_converged_)) {
    std::copy(x_n_.begin(), x_n_.begin() + n, state->x_mm.begin());
    std::copy(theta_n_.begin(), theta_n_.begin() + n - 1, state->theta_rad.begin());
    std::copy(d1_n_.begin(), d1_n_.begin() + n - 1, state->d1.begin());
    std::copy(ref_twist_n_.begin(), ref_twist_n_.begin() + n, state->ref_twist_rad.begin());
    return false;
  }
  for (int i = 0; i < n; ++i) state->v_mm_s[i] = (state->x_mm[i] - x_n_[i]) / h;
  for (int j = 0; j + 1 < n; ++j) {
    state->theta_rate_rad_s[j] = (state->theta_rad[j] - theta_n_[j]) / h;
  }
  // Contact forces of the new state, and segment tracking (which leaves system_ as it is:
  // contact acts on free nodes only, the base force on the Dirichlet ones).
  RecordContactForces(p, model_, vessel_, x_n_, lambda_n_, normal_n_, free_nodes, state);
  base_force_ready_ = system_at_result_;
  state->time_s += h;
  return true;
}

double RodStepper::BaseForce(const StepParameters& p, const ExternalForces& external,
                             const RodState& state) {
  // The elastic + damping gradient on the Dirichlet DOFs, at the state the last sub-step
  // ended in (x_trial_ and the sub-step's start copies are still those of that sub-step).
  const int n = state.num_active;
  // Minimise usually ended on a full evaluation at the state it returned: it is this one.
  if (!base_force_ready_) Evaluate(Mode::kFull, Frames::kState, p, external, state, true);
  base_force_ready_ = false;
  Vec3 reaction = Vec3::Zero();
  for (int node = n - 2; node < n; ++node) {
    for (int a = 0; a < 3; ++a) reaction[a] += system_.gradient()[4 * node + a];
  }
  return reaction.dot((state.x_mm[n - 2] - state.x_mm[n - 1]).normalized());
}

bool RodStepper::SolveStatic(const StepParameters& p, const ExternalForces& external,
                             int iterations, RodState* state) {
  StepParameters q = p;
  q.newton_step_tolerance = std::min(p.newton_step_tolerance, 1e-9);
  base_force_ready_ = false;
  return Minimise(q, external, false, iterations, state);
}

}  // namespace gw::sim
