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

#include <vector>

#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/physics/band_system.h"
#include "sim_core/physics/rod_geometry.h"
#include "sim_core/physics/rod_state.h"
#include "sim_core/physics/step_parameters.h"
#include "sim_core/physics/wire_model.h"

namespace gw::sim {

// The normal force and outward normal of each free node at the start of a sub-step (x_n),
// which friction lags; forces 0 without contact or vessel.
void LagContact(const StepParameters& p, const WireModel& model, const VesselTree* vessel,
                const std::vector<int>& segment, const std::vector<Vec3>& x_n, int free_nodes,
                std::vector<double>* lambda_n, std::vector<Vec3>* normal_n);

// Adds the contact energy of the free nodes at x and, with dynamics, the lagged friction of
// their displacement from x_n; `full` adds gradients and Hessian blocks too, else energy only.
void AddContactAndFriction(bool full, bool with_dynamics, const StepParameters& p,
                           const WireModel& model, const VesselTree& vessel,
                           const std::vector<int>& segment, const std::vector<Vec3>& x,
                           const std::vector<Vec3>& x_n, const std::vector<double>& lambda_n,
                           const std::vector<Vec3>& normal_n, int free_nodes, BandSystem* system);

// After a sub-step: tracks each free node's vessel segment and records its normal and
// friction force magnitudes in `state`.
void RecordContactForces(const StepParameters& p, const WireModel& model, const VesselTree* vessel,
                         const std::vector<Vec3>& x_n, const std::vector<double>& lambda_n,
                         const std::vector<Vec3>& normal_n, int free_nodes, RodState* state);

}  // namespace gw::sim
