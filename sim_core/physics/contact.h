// Contact and friction of the wire with the vessel wall, the sub-step's terms of the incremental
// potential (newton_step.h) and its outputs.
//
// Contact: a penalty 1/2 k g^2 on the signed gap g = lumen margin - contact radius (< 0 when
// the wire presses into the wall), each node tested only against its tracked vessel segment
// and the segments near it (VesselTree::QueryNear), so it cannot tunnel into a neighbouring
// vessel. As a residual sqrt(k) g with Jacobian -sqrt(k) n (n the outward normal).
// Friction: smoothed Coulomb (IPC, Li et al. 2020) on the tangential displacement u of the
// sub-step, mu lambda_n f0(|u|), with the normal force lambda_n and the tangent plane lagged
// from the start of the sub-step (LagContact); f0 is C1 with f0'(y) = 1 beyond eps = smoothing
// speed x h. Units: N, mm, s. No allocation: every vector is sized by the caller.
#pragma once

#include <array>
#include <vector>

#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/physics/band_system.h"
#include "sim_core/physics/rod_geometry.h"
#include "sim_core/physics/rod_state.h"
#include "sim_core/physics/step_parameters.h"
#include "sim_core/physics/wire_model.h"

namespace gw::sim {

// Per free node, the few vessel segments its lumen query can return while it stays within
// kRadiusMm of where the sub-step started (VesselTree::CandidatesNear). LagContact fills them
// once per sub-step; each of the sub-step's ~13 evaluations (sim_bench: 6.7 full and 6.7
// energy-only) then tests a node against these instead of its whole near set, with the same
// result (perf, random actions on the liver: the near-set queries were 22 % of the time). A node
// that moves farther, or has more than kCapacity candidates, is queried against its near set.
class LumenCandidates {
 public:
  static constexpr int kCapacity = 8;
  static constexpr double kRadiusMm = 1.0;

  explicit LumenCandidates(int num_nodes)
      : segments_(num_nodes),
        count_(num_nodes, 0),
        segment_(num_nodes, -1),
        centre_mm_(num_nodes, Vec3::Zero()) {}
  // Node i at `centre` in `segment`, where QueryNear gave `at_centre`.
  void Set(const VesselTree& vessel, int i, int segment, const Vec3& centre,
           const LumenQuery& at_centre);
  void Clear(int i) { count_[i] = 0; }
  // QueryNear(segment, p) for node i: from its list while `segment` is the one Set was given
  // and p is within kRadiusMm of the centre, else from the near set.
  LumenQuery Query(const VesselTree& vessel, int i, int segment, const Vec3& p) const;

 private:
  std::vector<std::array<int, kCapacity>> segments_;
  std::vector<int> count_;    // 0: no usable list
  std::vector<int> segment_;  // the segment each list was built for
  std::vector<Vec3> centre_mm_;
};

// The normal force and outward normal of each free node at the start of a sub-step (x_n),
// which friction lags, and the nodes' lumen candidates for the sub-step; forces 0 without
// contact or vessel.
void LagContact(const StepParameters& p, const WireModel& model, const VesselTree* vessel,
                const std::vector<int>& segment, const std::vector<Vec3>& x_n, int free_nodes,
                std::vector<double>* lambda_n, std::vector<Vec3>* normal_n,
                LumenCandidates* candidates);

// Adds the contact energy of the free nodes at x and, with dynamics, the lagged friction of
// their displacement from x_n; `full` adds gradients and Hessian blocks too, else energy only.
void AddContactAndFriction(bool full, bool with_dynamics, const StepParameters& p,
                           const WireModel& model, const VesselTree& vessel,
                           const std::vector<int>& segment, const std::vector<Vec3>& x,
                           const std::vector<Vec3>& x_n, const std::vector<double>& lambda_n,
                           const std::vector<Vec3>& normal_n, const LumenCandidates& candidates,
                           int free_nodes, BandSystem* system);

// After a sub-step: tracks each free node's vessel segment and records its normal and
// friction force magnitudes in `state`.
void RecordContactForces(const StepParameters& p, const WireModel& model, const VesselTree* vessel,
                         const std::vector<Vec3>& x_n, const std::vector<double>& lambda_n,
                         const std::vector<Vec3>& normal_n, int free_nodes, RodState* state);

}  // namespace gw::sim
