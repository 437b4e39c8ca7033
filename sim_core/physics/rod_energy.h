// Rod energy: the elastic energy of the discrete elastic rod (Bergou et al. 2008/2010) as a sum
// of squared residuals, E = 1/2 |r(q)|^2, with their Jacobians J = dr/dq: stretch per edge,
// bending (both sides, in material coordinates) and twist per vertex, over the DOFs q = (x_i,
// theta_i) of the active wire (4 per node, the last node's twist excluded). The Newton step
// (newton_step.h) assembles J^T r and the Gauss-Newton Hessian J^T J from these residuals and
// adds AddTensionStiffness; the stiffness damping reuses the same residuals. Units: N, mm, rad.
// Invariants: the rest shape (rest lengths and material curvatures) has zero energy; a rigid
// motion or turn of the whole wire leaves every residual unchanged.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim_core/physics/band_system.h"
#include "sim_core/physics/rod_geometry.h"
#include "sim_core/physics/wire_model.h"

namespace gw::sim {

// Sign of the reference twist's dependence on the edges for our conventions (edges point from
// the tip to the base; m_i measured from the transported d1_{i-1} to d1_i about t_i). Checked
// against finite differences of the transported frames in rod_physics_test.
inline constexpr double kReferenceTwistSign = 1.0;

// What the residuals need of one edge: its unit tangent and length, and its material frame
// (m1, m2) at its twist angle about the reference d1 re-orthogonalised to the tangent. Each
// edge serves two vertices; computed once per edge instead of twice (perf, random actions on
// the liver: the frames' sin/cos alone were 5 % of the time).
struct EdgeFrame {
  Vec3 t;
  double length_mm = 0;
  Vec3 m1, m2;
};

// Emits every elastic residual (stretch per edge, bend x2 and twist per vertex) of the active
// wire as emit(rows, k, dofs, J, r); J is row-major rows x k, only filled if `jacobian`.
// `edges` is scratch of at least n - 1 entries.
template <class Emit>
void ElasticResiduals(const WireModel& model, int n, const std::vector<Vec3>& x,
                      const std::vector<double>& theta, const std::vector<Vec3>& d1s,
                      const std::vector<double>& ref_twist, bool jacobian,
                      std::vector<EdgeFrame>* edges, Emit&& emit) {
  int dofs[BandSystem::kMaxResidualDofs];
  double J[BandSystem::kMaxResidualRows * BandSystem::kMaxResidualDofs];
  double r[BandSystem::kMaxResidualRows];
  for (int j = 0; j + 1 < n; ++j) {
    EdgeFrame& f = (*edges)[j];
    const Vec3 e = x[j + 1] - x[j];
    f.length_mm = e.norm();
    f.t = e / f.length_mm;
    const Vec3 d1 = (d1s[j] - d1s[j].dot(f.t) * f.t).normalized();
    MaterialFrame(f.t, d1, theta[j], &f.m1, &f.m2);
  }
  // Stretch: r = sqrt(EA / l0) (|e| - l0). The edge between the two Dirichlet nodes is fixed.
  for (int j = 0; j + 2 < n; ++j) {
    const double l = (*edges)[j].length_mm, l0 = model.rest_length_mm[j];
    const double w = std::sqrt(model.axial_stiffness_n[j] / l0);
    r[0] = w * (l - l0);
    if (jacobian) {
      const Vec3& t = (*edges)[j].t;
      for (int a = 0; a < 3; ++a) {
        dofs[a] = 4 * j + a;
        dofs[3 + a] = 4 * (j + 1) + a;
        J[a] = -w * t[a];
        J[3 + a] = w * t[a];
      }
    }
    emit(1, 6, dofs, J, r);
  }
  // Bending (both sides) and twist of a vertex as one 5-row residual over 11 DOFs:
  // x_{i-1}, theta_{i-1}, x_i, theta_i, x_{i+1}, in that order the consecutive DOFs
  // 4(i-1) .. 4(i-1)+10, so the band assembles them as one dense block. Bending is written in
  // material coordinates, r = wb ((kb.m2, -kb.m1) - (k1, k2)) per adjacent edge (rows 0-1, 2-3), as
  // in Bergou et al. 2008: invariant under rigid motions, so the stiffness damping on these
  // residuals does not resist turning a strained wire as a whole. Row 4 is twist.
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 a = x[i] - x[i - 1], b = x[i + 1] - x[i];
    const double la = (*edges)[i - 1].length_mm, lb_edge = (*edges)[i].length_mm;
    Vec3 kb;
    Mat3 dkb_da, dkb_db;
    CurvatureBinormal(a, b, &kb, jacobian ? &dkb_da : nullptr, &dkb_db);
    const double l0 = model.voronoi_length_mm[i];
    // At the clamp (the vertex onto the introducer's held edge) the wire bends on one side
    // only: half a Voronoi cell. A full cell there makes a cantilever ~4 % too soft.
    const double lb = i == n - 2 ? 0.5 * model.rest_length_mm[i - 1] : l0;
    const double wb = std::sqrt(model.bending_stiffness_n_mm2[i] / (2.0 * lb));
    const Eigen::Vector4d& k = model.rest_material_curvature[i];
    // Columns of the vertex residual's J.
    constexpr int kPrev = 0, kThetaPrev = 3, kMid = 4, kThetaNext = 7, kNext = 8;
    if (jacobian) {
      for (int c = 0; c < 11; ++c) dofs[c] = 4 * (i - 1) + c;
      std::fill(J, J + 5 * 11, 0.0);
    }
    for (int side = 0; side < 2; ++side) {
      const Vec3& m1 = (*edges)[i - 1 + side].m1;
      const Vec3& m2 = (*edges)[i - 1 + side].m2;
      r[2 * side] = wb * (kb.dot(m2) - k[2 * side]);
      r[2 * side + 1] = wb * (-kb.dot(m1) - k[2 * side + 1]);
      if (!jacobian) continue;
      // kb is normal to both edges, so the frame's transport with its edge drops out:
      // d(kb.m)/dx = m^T dkb/dx. Twist: dm1/dtheta = m2, dm2/dtheta = -m1.
      const Eigen::RowVector3d g2a = wb * m2.transpose() * dkb_da;
      const Eigen::RowVector3d g2b = wb * m2.transpose() * dkb_db;
      const Eigen::RowVector3d g1a = -wb * m1.transpose() * dkb_da;
      const Eigen::RowVector3d g1b = -wb * m1.transpose() * dkb_db;
      double* J0 = J + (2 * side) * 11;
      double* J1 = J + (2 * side + 1) * 11;
      for (int col = 0; col < 3; ++col) {
        J0[kPrev + col] = -g2a[col];
        J0[kMid + col] = g2a[col] - g2b[col];
        J0[kNext + col] = g2b[col];
        J1[kPrev + col] = -g1a[col];
        J1[kMid + col] = g1a[col] - g1b[col];
        J1[kNext + col] = g1b[col];
      }
      const int theta_column = side == 0 ? kThetaPrev : kThetaNext;
      J0[theta_column] = -wb * kb.dot(m1);
      J1[theta_column] = -wb * kb.dot(m2);
    }
    // Twist: r = sqrt(GJ / l0) (theta_i - theta_{i-1} + reference twist m_i). With frames
    // transported in time, m_i changes with the edges (Bergou et al. 2008, section 6):
    // dm_i/de_{i-1} = dm_i/de_i = kReferenceTwistSign kb / (2 |e|).
    const double wt = std::sqrt(model.torsional_stiffness_n_mm2[i] / l0);
    r[4] = wt * (theta[i] - theta[i - 1] + ref_twist[i]);
    if (jacobian) {
      const Vec3 dm_da = kReferenceTwistSign * kb / (2 * la);
      const Vec3 dm_db = kReferenceTwistSign * kb / (2 * lb_edge);
      double* Jr = J + 4 * 11;
      for (int a3 = 0; a3 < 3; ++a3) {
        Jr[kPrev + a3] = -wt * dm_da[a3];
        Jr[kMid + a3] = wt * (dm_da[a3] - dm_db[a3]);
        Jr[kNext + a3] = wt * dm_db[a3];
      }
      Jr[kThetaPrev] = -wt;
      Jr[kThetaNext] = wt;
    }
    emit(5, 11, dofs, J, r);
  }
}

// Gauss-Newton drops a stretched edge's lateral stiffness T/|e| (I - t t^T); with a stiff EA
// even a tiny strain makes it comparable to bending and Newton crawls. Adds it to `system` for
// every edge of the n active nodes that is in tension (in compression it would make the Hessian
// indefinite).
void AddTensionStiffness(const WireModel& model, int n, const std::vector<Vec3>& x,
                         BandSystem* system);

}  // namespace gw::sim
