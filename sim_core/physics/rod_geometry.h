// Discrete-rod kinematics (Bergou et al., "Discrete Elastic Rods", SIGGRAPH 2008):
// curvature binormal and its Jacobians, parallel transport, material frames, signed angles.
// Plain functions of their arguments; every formula's derivative is checked against finite
// differences in tests/sim_core/rod_geometry_test.cc.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace gw::sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

inline Mat3 Cross(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// kb = 2 a x b / (|a||b| + a.b) for consecutive edges a = e_{i-1}, b = e_i; |kb| =
// 2 tan(phi/2) with phi the turning angle. The denominator is floored so a folded-back wire
// (phi -> 180 deg) gives a huge but finite curvature instead of a division by zero.
inline void CurvatureBinormal(const Vec3& a, const Vec3& b, Vec3* kb, Mat3* dkb_da, Mat3* dkb_db) {
  const double la = a.norm(), lb = b.norm();
  const double denom = std::max(la * lb + a.dot(b), 1e-6 * la * lb);
  const Vec3 n = a.cross(b);
  *kb = (2.0 / denom) * n;
  if (!dkb_da) return;
  // d(a x b)/da = -[b]x, d(a x b)/db = [a]x; d(denom)/da = (lb/la) a + b, likewise for b.
  const Vec3 dda = (lb / la) * a + b;
  const Vec3 ddb = (la / lb) * b + a;
  *dkb_da = (2.0 / denom) * (-Cross(b)) - (*kb) * dda.transpose() / denom;
  *dkb_db = (2.0 / denom) * Cross(a) - (*kb) * ddb.transpose() / denom;
}

// Parallel transport of v from unit tangent t0 to unit tangent t1 (rotation about t0 x t1
// by the angle between them). Closed form: (t0.t1) v + b x v + (b.v) b / (1 + t0.t1).
inline Vec3 ParallelTransport(const Vec3& t0, const Vec3& t1, const Vec3& v) {
  const Vec3 b = t0.cross(t1);
  const double c = t0.dot(t1);
  if (c < -1.0 + 1e-12) return -v;  // antiparallel: any half turn; only for folded wires
  return c * v + b.cross(v) + (b.dot(v) / (1.0 + c)) * b;
}

// Angle from u to v about `axis` (all three not necessarily unit; u, v roughly ⊥ axis).
inline double SignedAngle(const Vec3& u, const Vec3& v, const Vec3& axis) {
  return std::atan2(u.cross(v).dot(axis.normalized()), u.dot(v));
}

// Reference twist at the vertex between edges with unit tangents t0, t1: the angle about t1
// from the previous edge's reference d1_prev, transported onto t1, to this edge's d1.
inline double ReferenceTwist(const Vec3& t0, const Vec3& t1, const Vec3& d1_prev, const Vec3& d1) {
  return SignedAngle(ParallelTransport(t0, t1, d1_prev), d1, t1);
}

// Material frame (m1, m2) of an edge with tangent t, reference d1 (⊥ t) and twist angle theta.
inline void MaterialFrame(const Vec3& t, const Vec3& d1, double theta, Vec3* m1, Vec3* m2) {
  const Vec3 d2 = t.cross(d1);
  const double c = std::cos(theta), s = std::sin(theta);
  *m1 = c * d1 + s * d2;
  *m2 = -s * d1 + c * d2;
}

}  // namespace gw::sim
