#include "sim_core/physics/simulator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim_core/imaging/tracking.h"
#include "sim_core/physics/rod_geometry.h"

namespace gw::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTrackingSpacingMm = 1.0;
constexpr int kMaxSubdivisions = 3;

}  // namespace

Simulator::Simulator(const gw::config::SimConfig& config, const VesselTree& vessel,
                     double control_period_s, ActionLimits limits)
    : config_(config),
      vessel_(vessel),
      // Enough wire for the longest insertion plus the two nodes on the introducer.
      wire_(BuildWireModel(config.wire(), config.max_inserted_length_mm() +
                                              3 * config.wire().shaft_edge_length_mm())),
      carm_(CArmFromConfig(config.imaging(), vessel)),
      control_period_s_(control_period_s),
      limits_(limits),
      drive_{config.drive().max_translation_acceleration_mm_s2(),
             config.drive().max_rotation_acceleration_rad_s2()} {
  if (!(drive_.max_translation_acceleration_mm_s2 >= 0 &&
        drive_.max_rotation_acceleration_rad_s2 >= 0 &&
        std::isfinite(drive_.max_translation_acceleration_mm_s2) &&
        std::isfinite(drive_.max_rotation_acceleration_rad_s2))) {
    throw std::invalid_argument("Simulator: the drive's accelerations must be finite and >= 0");
  }
  const auto& st = config_.stepper();
  params_.h_s = control_period_s_ / st.substeps_per_control_step();
  params_.rayleigh_mass = st.rayleigh_mass_damping();
  params_.rayleigh_stiffness = st.rayleigh_stiffness_damping();
  params_.max_newton_iterations = st.max_newton_iterations();
  params_.newton_step_tolerance = st.newton_tolerance();
  params_.contact_stiffness_n_mm = config_.contact().stiffness_n_per_mm();
  params_.friction_coefficient = config_.contact().friction_coefficient();
  params_.friction_smoothing_mm_s = config_.contact().friction_smoothing_speed_mm_s();
  // The tip may be withdrawn until two edges remain past the insertion point.
  min_inserted_mm_ = wire_.s_mm[2] + 1e-3;
  const auto solver =
      st.linear_solver() == gw::config::StepperConfig::CHOLMOD      ? LinearSolverKind::kCholmod
      : st.linear_solver() == gw::config::StepperConfig::EIGEN_LDLT ? LinearSolverKind::kEigenLdlt
                                                                    : LinearSolverKind::kLapackBand;
  stepper_ = std::make_unique<RodStepper>(wire_, &vessel_, solver);
  const int n = wire_.num_nodes();
  state_.x_mm.assign(n, Vec3::Zero());
  state_.v_mm_s.assign(n, Vec3::Zero());
  state_.theta_rad.assign(n, 0.0);
  state_.theta_rate_rad_s.assign(n, 0.0);
  state_.d1.assign(n, Vec3::UnitX());
  state_.ref_twist_rad.assign(n, 0.0);
  state_.segment.assign(n, vessel_.insertion_segment());
  state_.normal_force_n.assign(n, 0.0);
  state_.friction_force_n.assign(n, 0.0);
  scratch_.reserve(n + 1);
  output_.shape_mm.reserve(n);
  output_.tracking_mm.reserve(static_cast<size_t>(config_.max_inserted_length_mm()) + 2);
  output_.tracking_image_mm.reserve(output_.tracking_mm.capacity());
  Reset();
}

int Simulator::FreeNodesFor(double inserted_mm) const {
  const auto it = std::lower_bound(wire_.s_mm.begin(), wire_.s_mm.end(), inserted_mm);
  return static_cast<int>(it - wire_.s_mm.begin());
}

Vec3 Simulator::OnIntroducer(int node, double inserted_mm) const {
  const auto& ins = vessel_.insertion();
  return ins.point_mm + (inserted_mm - wire_.s_mm[node]) * ins.direction;
}

void Simulator::Place(double inserted_mm, double base_angle_rad) {
  const auto& ins = vessel_.insertion();
  const Vec3 dir = ins.direction;
  const Vec3 u = dir.unitOrthogonal();
  // Rest frame -> world: rest +z (tip to base) onto -dir, rest +y onto u.
  R_world_rest_.col(2) = -dir;
  R_world_rest_.col(1) = u;
  R_world_rest_.col(0) = u.cross(-dir);
  // Base rotation phi turns the material frame about the tangent t = -dir.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(base_angle_rad, -dir).toRotationMatrix();
  const std::vector<Vec3> rest = wire_.RestShape();
  const int n_all = wire_.num_nodes();
  const Vec3 anchor = rest[n_all - 1] + (inserted_mm - wire_.s_mm[n_all - 1]) * Vec3::UnitZ();
  for (int k = 0; k < n_all; ++k) {
    state_.x_mm[k] = ins.point_mm + turn * R_world_rest_ * (rest[k] - anchor);
    state_.v_mm_s[k].setZero();
  }
  // Reference frames: the rest material frames, turned; all twist angles measured from them
  // are 0, the base's included (its reference is the turned introducer frame).
  introducer_d1_ = turn * R_world_rest_ * Vec3::UnitX();
  for (int j = 0; j + 1 < n_all; ++j) {
    const Vec3 t_rest = (rest[j + 1] - rest[j]).normalized();
    state_.d1[j] = turn * R_world_rest_ * Vec3::UnitY().cross(t_rest);
    state_.theta_rad[j] = 0;
    state_.theta_rate_rad_s[j] = 0;
  }
  for (int i = 0; i < n_all; ++i) state_.ref_twist_rad[i] = 0;
  state_.inserted_mm = inserted_mm;
  state_.base_angle_rad = base_angle_rad;
  base_angle_at_placement_rad_ = base_angle_rad;
  const int free_nodes = FreeNodesFor(inserted_mm);
  state_.num_active = std::min(free_nodes + 2, n_all);
  // Track every free node from the insertion segment outwards along the wire.
  int segment = vessel_.insertion_segment();
  for (int k = n_all - 1; k >= 0; --k) {
    if (k < free_nodes) segment = vessel_.Track(segment, state_.x_mm[k], 8).segment;
    state_.segment[k] = segment;
    state_.normal_force_n[k] = 0;
    state_.friction_force_n[k] = 0;
  }
}

void Simulator::Reset() {
  Place(config_.initial_inserted_length_mm(), 0.0);
  state_.time_s = 0;
  state_.base_force_n = 0;
  step_ = 0;
  stalled_steps_ = 0;
  clamped_actions_ = 0;
  drive_speed_ = {};
  ComputeOutput(false, 0, 0);
}

void Simulator::SetInsertion(double inserted_mm, double base_angle_rad) {
  Place(std::clamp(inserted_mm, min_inserted_mm_, config_.max_inserted_length_mm()),
        base_angle_rad);
  drive_speed_ = {};
  ComputeOutput(false, 0, 0);
}

bool Simulator::SolveStatic(int iterations) {
  const bool ok = stepper_->SolveStatic(params_, external_, iterations, &state_);
  ComputeOutput(false, 0, 0);
  return ok;
}

void Simulator::UpdateActive(double inserted_from, double inserted_to) {
  const int n_old = state_.num_active;
  const int n_new = std::min(FreeNodesFor(inserted_to) + 2, wire_.num_nodes());
  if (n_new == n_old) return;
  const double theta_base = state_.theta_rad[n_old - 2];
  if (n_new > n_old) {
    // Nodes that emerge: on the introducer line where they are now, moving with the base.
    const double speed = (inserted_to - inserted_from) / params_.h_s;
    for (int k = n_old; k < n_new; ++k) {
      state_.x_mm[k] = OnIntroducer(k, inserted_from);
      state_.v_mm_s[k] = speed * vessel_.insertion().direction;
    }
    for (int k = n_old - 2; k < n_new; ++k) state_.segment[k] = vessel_.insertion_segment();
    for (int j = n_old - 1; j + 1 < n_new; ++j) {
      state_.d1[j] = introducer_d1_;
      state_.theta_rad[j] = theta_base;
      state_.theta_rate_rad_s[j] = 0;
    }
    for (int i = n_old - 1; i < n_new; ++i) state_.ref_twist_rad[i] = 0;
  } else {
    // Nodes withdrawn behind the insertion point become boundary nodes on the line.
    for (int j = n_new - 2; j + 1 < n_old; ++j) {
      state_.d1[j] = introducer_d1_;
      state_.theta_rad[j] = theta_base;
      state_.theta_rate_rad_s[j] = 0;
    }
    const int i = n_new - 2;
    if (i >= 1) {
      const Vec3 t0 = (state_.x_mm[i] - state_.x_mm[i - 1]).normalized();
      const Vec3 t1 = (state_.x_mm[i + 1] - state_.x_mm[i]).normalized();
      Vec3 d = state_.d1[i] - state_.d1[i].dot(t1) * t1;
      state_.d1[i] = d.normalized();
      state_.ref_twist_rad[i] = ReferenceTwist(t0, t1, state_.d1[i - 1], state_.d1[i]);
    }
  }
  state_.num_active = n_new;
}

bool Simulator::AdvanceSubstep(double h, double from, double to, double angle_to, int depth) {
  params_.h_s = h;
  UpdateActive(from, to);
  const int n = state_.num_active;
  DirichletTarget target;
  target.x_outer_mm = OnIntroducer(n - 1, to);
  target.x_inner_mm = OnIntroducer(n - 2, to);
  target.theta_rad = angle_to - base_angle_at_placement_rad_;
  // Until the last sub-division an unconverged Newton solve counts as a failure: hard steps
  // (jams, loops) get shorter sub-steps instead of an inaccurate state.
  params_.require_convergence = depth < kMaxSubdivisions;
  if (stepper_->Substep(params_, target, external_, &state_)) {
    state_.inserted_mm = to;
    state_.base_angle_rad = angle_to;
    output_.newton_iterations += stepper_->last_iterations();
    return true;
  }
  if (depth >= kMaxSubdivisions) return false;
  const double mid = 0.5 * (from + to);
  const double angle_mid = 0.5 * (state_.base_angle_rad + angle_to);
  return AdvanceSubstep(0.5 * h, from, mid, angle_mid, depth + 1) &&
         AdvanceSubstep(0.5 * h, mid, to, angle_to, depth + 1);
}

const StepOutput& Simulator::Step(const Action& requested) {
  Action a = requested;
  bool clamped = false;
  auto clamp = [&](double v, double limit) {
    if (!std::isfinite(v)) {
      clamped = true;
      return 0.0;  // a NaN command moves nothing
    }
    if (std::abs(v) > limit) clamped = true;
    return std::clamp(v, -limit, limit);
  };
  a.rotation_rad_s = clamp(a.rotation_rad_s, limits_.max_rotation_rad_s);
  a.translation_mm_s = clamp(a.translation_mm_s, limits_.max_translation_mm_s);
  if (clamped) ++clamped_actions_;

  const double T = control_period_s_;
  const double from = state_.inserted_mm;
  const double angle_from = state_.base_angle_rad;
  // Where the drive has the base at fraction f of the step. Without a ramp at constant speed,
  // the inserted length clamped at the step's end (bit for bit the simulator before the drive);
  // with one along the ramp, the inserted length clamped where it reaches a limit, and the
  // carriage standing there after it.
  const AxisRamp translation(drive_speed_.translation_mm_s, a.translation_mm_s,
                             drive_.max_translation_acceleration_mm_s2);
  const AxisRamp rotation(drive_speed_.rotation_rad_s, a.rotation_rad_s,
                          drive_.max_rotation_acceleration_rad_s2);
  const double max_inserted_mm = config_.max_inserted_length_mm();
  // Each branch whole: `from + v * T` compiles to the same fused multiply-add as before.
  const double to_unclamped =
      drive_.ramps() ? from + translation.DisplacementAt(T) : from + a.translation_mm_s * T;
  const double to = std::clamp(to_unclamped, min_inserted_mm_, max_inserted_mm);
  const double angle_to =
      drive_.ramps() ? angle_from + rotation.DisplacementAt(T) : angle_from + a.rotation_rad_s * T;
  auto inserted_at = [&](double f) {
    if (!drive_.ramps()) return from + f * (to - from);
    return std::clamp(from + translation.DisplacementAt(f * T), min_inserted_mm_, max_inserted_mm);
  };
  auto angle_at = [&](double f) {
    if (!drive_.ramps()) return angle_from + f * (angle_to - angle_from);
    return angle_from + rotation.DisplacementAt(f * T);
  };
  const int substeps = config_.stepper().substeps_per_control_step();
  const Vec3 tip_before = state_.x_mm[0];
  const int tip_segment_before = state_.segment[0];
  output_.newton_iterations = 0;
  for (int s = 0; s < substeps; ++s) {
    const double f0 = static_cast<double>(s) / substeps, f1 = static_cast<double>(s + 1) / substeps;
    if (!AdvanceSubstep(T / substeps, inserted_at(f0), inserted_at(f1), angle_at(f1), 0)) {
      throw SimulationError(
          "the wire simulation did not converge at t = " + std::to_string(state_.time_s) +
          " s (control step " + std::to_string(step_) + ") even with " +
          std::to_string(1 << kMaxSubdivisions) + "x smaller sub-steps");
    }
  }
  drive_speed_.translation_mm_s = to == to_unclamped ? translation.SpeedAt(T) : 0.0;
  drive_speed_.rotation_rad_s = rotation.SpeedAt(T);
  // params_.h_s is still the last (possibly sub-divided) sub-step's length here.
  state_.base_force_n = stepper_->BaseForce(params_, external_, state_);
  params_.h_s = T / substeps;
  ++step_;
  const Segment& seg = vessel_.segments()[tip_segment_before];
  const double tip_advance = (state_.x_mm[0] - tip_before).dot((seg.b_mm - seg.a_mm).normalized());
  ComputeOutput(clamped, tip_advance, to - from);
  return output_;
}

void Simulator::ComputeOutput(bool clamped, double tip_advance_mm, double inserted_advance_mm) {
  const int n = state_.num_active;
  const int free_nodes = n - 2;
  StepOutput& o = output_;
  o.step = step_;
  o.t_s = state_.time_s;
  o.inserted_mm = state_.inserted_mm;
  o.rotation_rad = state_.base_angle_rad;
  o.action_clamped = clamped;
  o.shape_mm.assign(state_.x_mm.begin(), state_.x_mm.begin() + n);
  o.tip_mm = state_.x_mm[0];
  o.tip_branch = vessel_.segments()[state_.segment[0]].branch;

  // Tracking points along the wire inside the body: the free nodes and the insertion point.
  scratch_.assign(state_.x_mm.begin(), state_.x_mm.begin() + free_nodes);
  scratch_.push_back(vessel_.insertion().point_mm);
  ResamplePolyline(scratch_, static_cast<int>(scratch_.size()), kTrackingSpacingMm,
                   static_cast<int>(state_.inserted_mm / kTrackingSpacingMm) + 1, &o.tracking_mm);
  const Eigen::Vector2d origin = carm_.ToIsocenterMm(vessel_.insertion().point_mm);
  o.tracking_image_mm.clear();
  for (const auto& p : o.tracking_mm) {
    o.tracking_image_mm.push_back(carm_.ToIsocenterMm(p) - origin);
  }

  o.max_contact_force_n = 0;
  o.total_contact_force_n = 0;
  for (int i = 0; i < free_nodes; ++i) {
    o.max_contact_force_n = std::max(o.max_contact_force_n, state_.normal_force_n[i]);
    o.total_contact_force_n += state_.normal_force_n[i];
  }

  WireSignals& s = o.signals;
  s.insertion_efficiency =
      std::abs(inserted_advance_mm) > 1e-6 ? tip_advance_mm / inserted_advance_mm : 1.0;
  const double chord = (state_.x_mm[0] - vessel_.insertion().point_mm).norm();
  s.slack_ratio = state_.inserted_mm / std::max(chord, 1e-6);
  s.max_turning_deg = 0;
  for (int i = 1; i + 1 < n; ++i) {
    if (wire_.rest_turning_rad[i] > 0) continue;  // the angled tip is bent on purpose
    const Vec3 a = state_.x_mm[i] - state_.x_mm[i - 1], b = state_.x_mm[i + 1] - state_.x_mm[i];
    const double turn = std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / kPi;
    s.max_turning_deg = std::max(s.max_turning_deg, turn);
  }
  s.fold_back = s.max_turning_deg > 100.0;
  s.self_proximity_mm = 1e9;
  for (int i = 0; i < free_nodes; ++i) {
    for (int j = i + 1; j < free_nodes; ++j) {
      if (wire_.s_mm[j] - wire_.s_mm[i] < 10.0) continue;
      s.self_proximity_mm = std::min(s.self_proximity_mm, (state_.x_mm[i] - state_.x_mm[j]).norm());
    }
  }
  s.base_force_n = state_.base_force_n;
  double twist = 0;
  for (int i = 1; i + 1 < n; ++i) {
    twist += state_.theta_rad[i] - state_.theta_rad[i - 1] + state_.ref_twist_rad[i];
  }
  s.twist_lag_rad = twist;
  if (inserted_advance_mm > 0.3 && tip_advance_mm < 0.1 * inserted_advance_mm) {
    ++stalled_steps_;
  } else if (inserted_advance_mm > 0.3 || inserted_advance_mm < 0) {
    stalled_steps_ = 0;
  }
  s.stalled_steps = stalled_steps_;
  s.entangled = s.fold_back || s.self_proximity_mm < 1.5 || stalled_steps_ >= 8;
}

}  // namespace gw::sim
