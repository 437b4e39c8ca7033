// The rod's derivatives against finite differences: the energy gradient (every Jacobian of
// the bending, twist and stretch residuals) and, at the rest shape, the Gauss-Newton Hessian.
// The reference energy transports the twist frames in space with the edges, as the
// simulator does between Newton iterates.
#include "sim_core/physics/rod_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "sim_core/physics/newton_step.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

// The frames of `from` transported onto the positions of `to`, reference twist recomputed.
void TransportFrames(const RodState& from, RodState* to) {
  const int n = to->num_active;
  for (int j = 0; j + 1 < n; ++j) {
    const Vec3 t0 = (from.x_mm[j + 1] - from.x_mm[j]).normalized();
    const Vec3 t1 = (to->x_mm[j + 1] - to->x_mm[j]).normalized();
    Vec3 d = ParallelTransport(t0, t1, from.d1[j]);
    d -= d.dot(t1) * t1;
    to->d1[j] = d.normalized();
  }
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 t0 = (to->x_mm[i] - to->x_mm[i - 1]).normalized();
    const Vec3 t1 = (to->x_mm[i + 1] - to->x_mm[i]).normalized();
    to->ref_twist_rad[i] = ReferenceTwist(t0, t1, to->d1[i - 1], to->d1[i]);
  }
}

// The state moved by +h along DOF d (positions carry their frames along, twists do not).
RodState Perturbed(const RodState& state, int d, double h) {
  RodState out = state;
  if ((d & 3) == 3) {
    out.theta_rad[d >> 2] += h;
  } else {
    out.x_mm[d >> 2][d & 3] += h;
    TransportFrames(state, &out);
  }
  return out;
}

struct SmallRod {
  WireModel model;
  RodState state;
};

// A 9-node wire with a 45 deg angled tip over 4 mm, perturbed or not.
SmallRod MakeRod(double noise_mm, double twist_noise_rad, unsigned seed) {
  auto wire = testing::DefaultSimConfig().wire();
  wire.set_tip_length_mm(6);
  wire.set_tip_bend_length_mm(4);
  SmallRod rod{BuildWireModel(wire, 9), {}};
  const int n = rod.model.num_nodes();
  RodState& s = rod.state;
  s.num_active = n;
  s.x_mm = rod.model.RestShape();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 1);
  for (auto& p : s.x_mm) p += noise_mm * Vec3(noise(rng), noise(rng), noise(rng));
  s.theta_rad.assign(n, 0);
  for (auto& t : s.theta_rad) t = twist_noise_rad * noise(rng);
  s.d1.assign(n, Vec3::UnitX());
  s.ref_twist_rad.assign(n, 0);
  const auto rest = rod.model.RestShape();
  for (int j = 0; j + 1 < n; ++j) {
    // The rest material frame (m2 = +y) carried onto the perturbed edge.
    const Vec3 t_rest = (rest[j + 1] - rest[j]).normalized();
    Vec3 d = ParallelTransport(t_rest, (s.x_mm[j + 1] - s.x_mm[j]).normalized(),
                               Vec3::UnitY().cross(t_rest));
    s.d1[j] = d.normalized();
  }
  TransportFrames(s, &s);
  return rod;
}

TEST(RodGeometry, CurvatureBinormalMagnitudeIsTwiceTanHalfAngle) {
  const double phi = 0.7;
  const Vec3 a(0, 0, 1), b(std::sin(phi), 0, std::cos(phi));
  Vec3 kb;
  CurvatureBinormal(a, b, &kb, nullptr, nullptr);
  EXPECT_NEAR(kb.norm(), 2 * std::tan(phi / 2), 1e-12);
  EXPECT_NEAR(kb.normalized().dot(a.cross(b).normalized()), 1.0, 1e-12);
}

TEST(RodGeometry, ParallelTransportMapsTangentAndKeepsOrthogonality) {
  const Vec3 t0 = Vec3(1, 2, 3).normalized(), t1 = Vec3(-1, 0.5, 2).normalized();
  const Vec3 u = t0.unitOrthogonal();
  const Vec3 v = ParallelTransport(t0, t1, u);
  EXPECT_NEAR(ParallelTransport(t0, t1, t0).dot(t1), 1.0, 1e-12);
  EXPECT_NEAR(v.dot(t1), 0.0, 1e-12);
  EXPECT_NEAR(v.norm(), 1.0, 1e-12);
}

TEST(RodGeometry, RestShapeHasZeroElasticEnergy) {
  SmallRod rod = MakeRod(0, 0, 1);
  RodStepper stepper(rod.model, nullptr);
  EXPECT_NEAR(stepper.ElasticEnergy(rod.state), 0.0, 1e-18);
}

TEST(RodGeometry, ElasticGradientMatchesFiniteDifferences) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SmallRod rod = MakeRod(0.2, 0.3, seed);
    RodStepper stepper(rod.model, nullptr);
    std::vector<double> gradient;
    stepper.ElasticGradient(rod.state, &gradient);
    const int dofs = 4 * rod.state.num_active - 1;
    double scale = 0;
    for (double g : gradient) scale = std::max(scale, std::abs(g));
    ASSERT_GT(scale, 1.0);  // a perturbed rod has forces to check
    for (int d = 0; d < dofs; ++d) {
      const double h = 1e-6;
      const RodState plus = Perturbed(rod.state, d, h), minus = Perturbed(rod.state, d, -h);
      const double fd = (stepper.ElasticEnergy(plus) - stepper.ElasticEnergy(minus)) / (2 * h);
      EXPECT_NEAR(gradient[d], fd, 1e-6 * scale) << "seed " << seed << " dof " << d;
    }
  }
}

TEST(RodGeometry, GaussNewtonHessianIsExactAtTheRestShapeTurnedAboutTheShaft) {
  SmallRod rod = MakeRod(0, 0, 1);
  // Turn the whole rest shape (and its frames) about the shaft: still zero energy, so the
  // Gauss-Newton Hessian must equal the true one.
  const int n = rod.state.num_active;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 base = rod.state.x_mm[n - 1];
  for (auto& p : rod.state.x_mm) p = base + turn * (p - base);
  for (auto& d : rod.state.d1) d = turn * d;
  RodStepper stepper(rod.model, nullptr);
  std::vector<double> gradient, hessian;
  stepper.ElasticGradient(rod.state, &gradient, &hessian);
  const int dofs = 4 * n - 1;
  double scale = 0;
  for (double h : hessian) scale = std::max(scale, std::abs(h));
  for (int d = 0; d < dofs; ++d) {
    const double h = 1e-6;
    const RodState plus = Perturbed(rod.state, d, h), minus = Perturbed(rod.state, d, -h);
    std::vector<double> gp, gm;
    stepper.ElasticGradient(plus, &gp);
    stepper.ElasticGradient(minus, &gm);
    for (int e = 0; e < dofs; ++e) {
      EXPECT_NEAR(hessian[static_cast<size_t>(e) * dofs + d], (gp[e] - gm[e]) / (2 * h),
                  1e-6 * scale)
          << "entry " << e << "," << d;
    }
  }
}

}  // namespace
}  // namespace gw::sim
