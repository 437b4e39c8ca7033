// The simulator against closed forms and plain physical facts (issue: sim_core tests).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sim_core/physics/rod_geometry.h"
#include "sim_core/physics/simulator.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kControlPeriodS = 1.0 / 7.5;

// Direction the angled tip points to, in the plane normal to the insertion direction.
Vec3 TipLateral(const Simulator& sim) {
  const auto& x = sim.state().x_mm;
  const Vec3 dir = sim.vessel().insertion().direction;
  // The last tip edge against the straight shaft near the end of the tip.
  const Vec3 tip_dir = (x[0] - x[1]).normalized();
  Vec3 lateral = tip_dir - tip_dir.dot(dir) * dir;
  return lateral.normalized();
}

TEST(RodPhysics, CantileverTipDeflectionMatchesPL3Over3EI) {
  auto config = testing::DefaultSimConfig();
  auto* w = config.mutable_wire();
  w->set_tip_angle_deg(0);
  w->set_tip_bending_stiffness_n_mm2(150);  // uniform EI
  w->set_shaft_edge_length_mm(1);
  config.set_max_inserted_length_mm(60);
  const VesselTree space(testing::StraightTube(100));
  Simulator sim(config, space, kControlPeriodS);
  sim.parameters().contact = false;
  sim.SetInsertion(40, 0);
  const int n = sim.state().num_active;
  const double length = sim.wire().s_mm[n - 2];  // tip to the clamp
  ASSERT_NEAR(length, 40.0, 1e-9);
  sim.external_forces().force_n.assign(sim.wire().num_nodes(), Vec3::Zero());
  const double load_n = 0.005;
  const Vec3 lateral = sim.vessel().insertion().direction.unitOrthogonal();
  sim.external_forces().force_n[0] = load_n * lateral;
  ASSERT_TRUE(sim.SolveStatic(60));
  const double deflection = (sim.state().x_mm[0] - Vec3(0, 0, 0)).dot(lateral);
  const double expected = load_n * std::pow(length, 3) / (3 * 150.0);
  EXPECT_NEAR(deflection / expected, 1.0, 0.02) << deflection << " vs " << expected;
}

TEST(RodPhysics, FreeAngledTipKeepsItsRestShape) {
  auto config = testing::DefaultSimConfig();
  const VesselTree space(testing::StraightTube(100));
  Simulator sim(config, space, kControlPeriodS);
  sim.parameters().contact = false;
  sim.SetInsertion(60, 0);
  for (int k = 0; k < 10; ++k) sim.Step(Action{0, 0});
  // The tip edge leaves the shaft at the configured 45 deg.
  const auto& x = sim.state().x_mm;
  const Vec3 dir = sim.vessel().insertion().direction;
  const double angle = std::acos((x[0] - x[1]).normalized().dot(dir)) * 180 / kPi;
  EXPECT_NEAR(angle, 45.0, 0.5);
  // And the shape is the rest shape: the distance of every node from its rest position.
  const auto rest = sim.wire().RestShape();
  const int n = sim.state().num_active;
  for (int i = 0; i + 2 < n; ++i) {
    const double arc_rest = (rest[i] - rest[0]).norm();
    EXPECT_NEAR((x[i] - x[0]).norm(), arc_rest, 1e-3) << "node " << i;
  }
}

TEST(RodPhysics, BaseRotationReachesTheTipOneToOneWithoutFriction) {
  auto config = testing::DefaultSimConfig();
  const VesselTree space(testing::StraightTube(100));
  for (double target : {1.0, 2.5, -2.0}) {
    Simulator sim(config, space, kControlPeriodS);
    sim.parameters().contact = false;
    sim.SetInsertion(80, 0);
    const Vec3 start = TipLateral(sim);
    const double rate = 3.0 * (target > 0 ? 1 : -1);
    const int steps = static_cast<int>(std::floor(std::abs(target) / (3.0 * kControlPeriodS)));
    for (int k = 0; k < steps; ++k) sim.Step(Action{rate, 0});
    const double rest_angle = target - steps * rate * kControlPeriodS;
    sim.Step(Action{rest_angle / kControlPeriodS, 0});
    // Let the twist settle (Rayleigh 0.2 K: time constant 0.2 s).
    for (int k = 0; k < 10; ++k) sim.Step(Action{0, 0});
    const Vec3 axis = -sim.vessel().insertion().direction;  // rotation is about t = -dir
    const double turned = SignedAngle(start, TipLateral(sim), axis);
    EXPECT_NEAR(sim.state().base_angle_rad, target, 1e-9);
    const double wrapped = std::remainder(target, 2 * kPi);
    EXPECT_NEAR(turned, wrapped, 2.0 * kPi / 180) << "target " << target;
  }
}

TEST(RodPhysics, PushingInAStraightTubeAdvancesTheTipByTheInsertedLength) {
  auto config = testing::DefaultSimConfig();
  config.mutable_wire()->set_tip_angle_deg(0);
  const VesselTree tube(testing::StraightTube(3.0));
  Simulator sim(config, tube, kControlPeriodS);
  const double tip_before = sim.state().x_mm[0].z();
  const double inserted_before = sim.state().inserted_mm;
  for (int k = 0; k < 40; ++k) sim.Step(Action{0, 10});
  for (int k = 0; k < 5; ++k) sim.Step(Action{0, 0});
  const double pushed = sim.state().inserted_mm - inserted_before;
  EXPECT_NEAR(pushed, 40 * 10 * kControlPeriodS, 1e-9);
  const double advanced = sim.state().x_mm[0].z() - tip_before;
  EXPECT_GT(advanced, 0.98 * pushed);
  EXPECT_LT(advanced, 1.001 * pushed);
}

TEST(RodPhysics, RotatingTheAngledTipTowardsABranchThenPushingEntersIt) {
  auto config = testing::DefaultSimConfig();
  const VesselTree y(testing::YBifurcation(40));
  for (const std::string branch : {"left", "right"}) {
    Simulator sim(config, y, kControlPeriodS);
    // Advance to just below the bifurcation: 43 mm inserted, as 10 mm at reset + 25 steps.
    while (sim.state().inserted_mm < 43.0) sim.Step(Action{0, 10});
    const Vec3 want(branch == "left" ? -1.0 : 1.0, 0, 0);
    const Vec3 axis = -y.insertion().direction;
    const double needed = SignedAngle(TipLateral(sim), want, axis);
    const double rate = needed > 0 ? 3.0 : -3.0;
    const int steps = static_cast<int>(std::abs(needed) / (3.0 * kControlPeriodS));
    for (int k = 0; k < steps; ++k) sim.Step(Action{rate, 0});
    sim.Step(Action{(needed - steps * rate * kControlPeriodS) / kControlPeriodS, 0});
    for (int k = 0; k < 25; ++k) sim.Step(Action{0, 0});  // the tip follows the base
    ASSERT_GT(TipLateral(sim).dot(want), 0.95) << "the tip does not face " << branch;
    // Push: the first branch the tip enters is the one it faces, and it gets well inside.
    std::string first_entered;
    double deepest_mm = 0;
    for (int k = 0; k < 60; ++k) {
      const auto& out = sim.Step(Action{0, 5});
      const std::string& now = y.branches()[out.tip_branch].name;
      if (now != "trunk" && first_entered.empty()) first_entered = now;
      if (now == branch) {
        const Segment& seg = y.segments()[sim.state().segment[0]];
        deepest_mm = std::max(deepest_mm, (out.tip_mm - y.branches()[out.tip_branch].points_mm[0])
                                              .dot((seg.b_mm - seg.a_mm).normalized()));
      }
    }
    EXPECT_EQ(first_entered, branch);
    EXPECT_GT(deepest_mm, 5.0) << branch;
  }
}

// Capstan: pulling a wire back around a frictional bend of angle theta against a tension T1 at
// its far end takes T2 = T1 e^(mu theta). A limp wire (EI 0.5 N mm^2, bending forces
// negligible against 0.2 N) slides back at 2 mm/s, above the friction smoothing speed, with
// Rayleigh damping nearly off so no viscous force adds to the friction.
double CapstanRatio(double mu, double theta) {
  auto config = testing::DefaultSimConfig();
  auto* w = config.mutable_wire();
  w->set_tip_angle_deg(0);
  w->set_tip_bending_stiffness_n_mm2(0.5);
  w->set_shaft_bending_stiffness_n_mm2(0.5);
  w->set_shaft_edge_length_mm(2);
  config.mutable_contact()->set_friction_coefficient(mu);
  config.mutable_stepper()->set_rayleigh_stiffness_damping(0.001);
  const VesselTree tube(testing::BentTube(theta));
  Simulator sim(config, tube, kControlPeriodS);
  // Thread the wire through the bend and 40 mm beyond it.
  while (sim.state().inserted_mm < 35 + 20 * theta + 40) sim.Step(Action{0, 10});
  const double tension_n = 0.2;
  sim.external_forces().force_n.assign(sim.wire().num_nodes(), Vec3::Zero());
  sim.external_forces().force_n[0] = tension_n * Vec3(std::sin(theta), 0, std::cos(theta));
  for (int k = 0; k < 10; ++k) sim.Step(Action{0, 0});
  double pull_n = 0;
  int samples = 0;
  for (int k = 0; k < 60; ++k) {
    const auto& out = sim.Step(Action{0, -2});
    if (k < 30) continue;  // steady sliding only
    pull_n += -out.signals.base_force_n;  // tension at the base is a negative push
    ++samples;
  }
  return pull_n / samples / tension_n;
}

TEST(RodPhysics, CapstanFrictionAroundABendGrowsAsExpMuTheta) {
  for (double mu : {0.1, 0.3}) {
    for (double theta : {kPi / 2, kPi}) {
      const double expected = std::exp(mu * theta);
      EXPECT_NEAR(CapstanRatio(mu, theta) / expected, 1.0, 0.10)
          << "mu " << mu << " theta " << theta;
    }
  }
  // Without friction the bend costs (almost) nothing.
  EXPECT_NEAR(CapstanRatio(0.0, kPi / 2), 1.0, 0.10);
}

TEST(RodPhysics, SameActionsGiveTheSameTrajectoryBitForBit) {
  auto config = testing::DefaultSimConfig();
  const VesselTree y(testing::YBifurcation(40));
  std::vector<Vec3> first;
  for (int run = 0; run < 2; ++run) {
    Simulator sim(config, y, kControlPeriodS);
    std::mt19937_64 rng(5);
    for (int k = 0; k < 150; ++k) {
      const double r = static_cast<double>(rng() % 2001) / 1000.0 - 1.0;
      const double t = static_cast<double>(rng() % 2001) / 1000.0 - 0.7;
      sim.Step(Action{6.0 * r, 10.0 * t});
    }
    const auto& x = sim.state().x_mm;
    if (run == 0) {
      first.assign(x.begin(), x.begin() + sim.state().num_active);
    } else {
      ASSERT_EQ(static_cast<size_t>(sim.state().num_active), first.size());
      for (size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(first[i].x(), x[i].x());
        EXPECT_EQ(first[i].y(), x[i].y());
        EXPECT_EQ(first[i].z(), x[i].z());
      }
    }
  }
}

TEST(RodPhysics, OutOfRangeAndNonFiniteCommandsAreClampedAndCounted) {
  auto config = testing::DefaultSimConfig();
  const VesselTree tube(testing::StraightTube(3.0));
  Simulator sim(config, tube, kControlPeriodS);
  const double before = sim.state().inserted_mm;
  const auto& out = sim.Step(Action{100.0, 50.0});
  EXPECT_TRUE(out.action_clamped);
  EXPECT_NEAR(sim.state().inserted_mm - before, 10.0 * kControlPeriodS, 1e-9);
  EXPECT_NEAR(sim.state().base_angle_rad, 6.28 * kControlPeriodS, 1e-9);
  sim.Step(Action{std::nan(""), std::nan("")});
  EXPECT_EQ(sim.clamped_actions(), 2u);
  EXPECT_TRUE(sim.state().x_mm[0].allFinite());
  // Retraction stops at the minimum insertion, never negative.
  for (int k = 0; k < 30; ++k) sim.Step(Action{0, -10});
  EXPECT_NEAR(sim.state().inserted_mm, sim.min_inserted_mm(), 1e-9);
  EXPECT_GT(sim.state().inserted_mm, 0);
}

// A rigid turn is not a deformation: the stiffness damping (Rayleigh beta K) damps strain rates,
// so in free space the angled tip turns with the base within the same control step. Damping
// the strains linearised at the start of a sub-step instead resisted finite rotations through
// the near-inextensible EA: this test then measured the tip at 0.28 rad after 3.35 rad of base
// rotation, catching up only seconds later.
TEST(RodPhysics, TheAngledTipTurnsWithTheBaseWithoutLagInFreeSpace) {
  auto config = testing::DefaultSimConfig();
  const VesselTree space(testing::StraightTube(100));
  Simulator sim(config, space, kControlPeriodS);
  sim.parameters().contact = false;
  sim.SetInsertion(80, 0);
  const Vec3 start = TipLateral(sim);
  const Vec3 axis = -sim.vessel().insertion().direction;
  for (int k = 0; k < 4; ++k) {
    sim.Step(Action{6.28, 0});
    const double turned = SignedAngle(start, TipLateral(sim), axis);
    const double base = std::remainder(sim.state().base_angle_rad, 2 * kPi);
    EXPECT_NEAR(std::remainder(turned - base, 2 * kPi), 0.0, 3.0 * kPi / 180) << "step " << k;
  }
}


// The liver's side branches (2-6 mm wide, 40-70 deg off a parent about 9 mm wide where they
// leave it) must be enterable, or their targets are unreachable whatever the policy learns.
// With the tip turned towards the branch at its ostium, pushing takes it deep inside, even the
// narrowest (2 mm). Measured: 55 and 70 deg branches of 2-6 mm to their 40 mm ends; at 40 deg
// the tip gets 12-17 mm in, then the straight shaft draws it back into the trunk.
TEST(RodPhysics, TheTurnedTipEntersASteepNarrowSideBranch) {
  for (double angle_deg : {55.0, 70.0}) {
    const VesselTree tree(testing::SideBranch(angle_deg, 4.5, 1.0));
    const BranchSpec& side = tree.branches()[1];
    const Vec3 side_axis = (side.points_mm[1] - side.points_mm[0]).normalized();
    Simulator sim(testing::DefaultSimConfig(), tree, kControlPeriodS);
    while (sim.output().tip_mm.z() < -25) sim.Step(Action{0, 10});
    const Vec3 want(1, 0, 0);  // the side branch leaves towards +x
    const Vec3 axis = -tree.insertion().direction;
    for (int k = 0; k < 12; ++k) {
      const double needed = SignedAngle(TipLateral(sim), want, axis);
      sim.Step(Action{std::clamp(0.7 * needed / kControlPeriodS, -6.28, 6.28), 0});
    }
    ASSERT_GT(TipLateral(sim).dot(want), 0.95) << angle_deg << " deg";
    while (sim.output().tip_mm.z() < 0) sim.Step(Action{0, 5});  // tip at the ostium
    double deepest_mm = 0;
    for (int k = 0; k < 60; ++k) {
      const auto& out = sim.Step(Action{0, 5});
      if (out.tip_branch != 1) continue;
      deepest_mm = std::max(deepest_mm, (out.tip_mm - side.points_mm[0]).dot(side_axis));
    }
    EXPECT_GT(deepest_mm, 20.0) << angle_deg << " deg";
  }
}
}  // namespace
}  // namespace gw::sim
