#include "sim_core/physics/contact.h"

#include <algorithm>
#include <cmath>

namespace gw::sim {

void LumenCandidates::Set(const VesselTree& vessel, int i, int segment, const Vec3& centre,
                          const LumenQuery& at_centre) {
  const int count =
      vessel.CandidatesNear(segment, centre, at_centre, kRadiusMm, kCapacity, segments_[i].data());
  count_[i] = count <= kCapacity ? count : 0;
  segment_[i] = segment;
  centre_mm_[i] = centre;
}

LumenQuery LumenCandidates::Query(const VesselTree& vessel, int i, int segment,
                                  const Vec3& p) const {
  if (count_[i] > 0 && segment == segment_[i] &&
      (p - centre_mm_[i]).squaredNorm() <= kRadiusMm * kRadiusMm) {
    return vessel.QueryCandidates(segments_[i].data(), count_[i], p);
  }
  return vessel.QueryNear(segment, p);
}

void LagContact(const StepParameters& p, const WireModel& model, const VesselTree* vessel,
                const std::vector<int>& segment, const std::vector<Vec3>& x_n, int free_nodes,
                std::vector<double>* lambda_n, std::vector<Vec3>* normal_n,
                LumenCandidates* candidates) {
  for (int i = 0; i < free_nodes; ++i) {
    (*lambda_n)[i] = 0;
    candidates->Clear(i);
    if (!p.contact || !vessel) continue;
    const LumenQuery q = vessel->QueryNear(segment[i], x_n[i]);
    candidates->Set(*vessel, i, segment[i], x_n[i], q);
    const double gap = q.margin_mm - model.contact_radius_mm;
    (*lambda_n)[i] = gap < 0 ? -p.contact_stiffness_n_mm * gap : 0.0;
    (*normal_n)[i] = q.outward;
  }
}

void AddContactAndFriction(bool full, bool with_dynamics, const StepParameters& p,
                           const WireModel& model, const VesselTree& vessel,
                           const std::vector<int>& segment, const std::vector<Vec3>& x,
                           const std::vector<Vec3>& x_n, const std::vector<double>& lambda_n,
                           const std::vector<Vec3>& normal_n, const LumenCandidates& candidates,
                           int free_nodes, BandSystem* system) {
  const double k = p.contact_stiffness_n_mm;
  const double sk = std::sqrt(k);
  const double eps = p.friction_smoothing_mm_s * p.h_s;
  for (int i = 0; i < free_nodes; ++i) {
    const LumenQuery q = candidates.Query(vessel, i, segment[i], x[i]);
    const double gap = q.margin_mm - model.contact_radius_mm;
    if (gap < 0) {
      if (full) {
        int dofs[3] = {4 * i, 4 * i + 1, 4 * i + 2};
        // d(gap)/dx = -outward.
        double J[3] = {-sk * q.outward.x(), -sk * q.outward.y(), -sk * q.outward.z()};
        double r = sk * gap;
        system->AddResidual(1, 3, dofs, J, &r);
      } else {
        system->AddEnergy(0.5 * k * gap * gap);
      }
    }
    if (!with_dynamics || lambda_n[i] <= 0 || p.friction_coefficient <= 0) continue;
    // Lagged smoothed Coulomb friction on the tangential displacement of this sub-step.
    const Vec3& nrm = normal_n[i];
    const Vec3 du = x[i] - x_n[i];
    const Vec3 u = du - du.dot(nrm) * nrm;
    const double y = u.norm();
    const double scale = p.friction_coefficient * lambda_n[i];
    double f0, f1_over_y;
    if (y < eps) {
      f0 = -y * y * y / (3 * eps * eps) + y * y / eps + eps / 3;
      f1_over_y = 2.0 / eps - y / (eps * eps);
    } else {
      f0 = y;
      f1_over_y = 1.0 / y;
    }
    if (full) {
      const Vec3 g = scale * f1_over_y * u;
      const Mat3 hmat = scale * f1_over_y * (Mat3::Identity() - nrm * nrm.transpose());
      double hh[9], gg[3] = {g.x(), g.y(), g.z()};
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) hh[r * 3 + c] = hmat(r, c);
      }
      system->AddNodeBlock(i, hh, gg, scale * f0);
    } else {
      system->AddEnergy(scale * f0);
    }
  }
}

void RecordContactForces(const StepParameters& p, const WireModel& model, const VesselTree* vessel,
                         const std::vector<Vec3>& x_n, const std::vector<double>& lambda_n,
                         const std::vector<Vec3>& normal_n, int free_nodes, RodState* state) {
  for (int i = 0; i < free_nodes; ++i) {
    if (vessel) {
      const LumenQuery q = vessel->Track(state->segment[i], state->x_mm[i]);
      state->segment[i] = q.segment;
      const double gap = q.margin_mm - model.contact_radius_mm;
      state->normal_force_n[i] = p.contact ? std::max(0.0, -p.contact_stiffness_n_mm * gap) : 0;
    }
    const Vec3 du = state->x_mm[i] - x_n[i];
    const Vec3 u = du - du.dot(normal_n[i]) * normal_n[i];
    const double eps = p.friction_smoothing_mm_s * p.h_s;
    const double y = u.norm();
    const double f1 = y < eps ? 2 * y / eps - y * y / (eps * eps) : 1.0;
    state->friction_force_n[i] = p.friction_coefficient * lambda_n[i] * f1;
  }
}

}  // namespace gw::sim
