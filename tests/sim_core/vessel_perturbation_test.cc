// PerturbVessel: the twin's phantom. No spread is the model itself; a seed names one phantom;
// radii, lengths and angles move by the drawn amounts and no more; every child still leaves its
// parent's lumen, and the liver's phantom is a valid tree the wire can be inserted into.
#include "sim_core/anatomy/vessel_perturbation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim_core/anatomy/vessel_file.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

double Angle(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

TEST(VesselPerturbation, NoSpreadIsTheModel) {
  const VesselSpec model = LoadVesselSpec("porcine_liver_v2");
  const VesselSpec same = PerturbVessel(model, {});
  ASSERT_EQ(same.branches.size(), model.branches.size());
  for (size_t b = 0; b < model.branches.size(); ++b)
    for (size_t k = 0; k < model.branches[b].points_mm.size(); ++k) {
      EXPECT_LT((same.branches[b].points_mm[k] - model.branches[b].points_mm[k]).norm(), 1e-12);
      EXPECT_EQ(same.branches[b].radii_mm[k], model.branches[b].radii_mm[k]);
    }
}

TEST(VesselPerturbation, ASeedNamesOnePhantomAndTheDrawsStayInTheirBounds) {
  const VesselSpec model = LoadVesselSpec("porcine_liver_v2");
  VesselPerturbation p;
  p.radius_scale_sd = 0.1;
  p.angle_sd_deg = 5;
  p.length_scale_sd = 0.05;
  p.seed = 7;
  const VesselSpec a = PerturbVessel(model, p), b = PerturbVessel(model, p);
  p.seed = 8;
  const VesselSpec other = PerturbVessel(model, p);
  double moved_mm = 0, differs_mm = 0;
  for (size_t i = 0; i < model.branches.size(); ++i) {
    const BranchSpec &m = model.branches[i], &x = a.branches[i];
    for (size_t k = 0; k < m.points_mm.size(); ++k) {
      EXPECT_EQ(x.points_mm[k], b.branches[i].points_mm[k]) << "the same seed, another phantom";
      moved_mm = std::max(moved_mm, (x.points_mm[k] - m.points_mm[k]).norm());
      differs_mm = std::max(differs_mm, (x.points_mm[k] - other.branches[i].points_mm[k]).norm());
    }
    // One radius scale per branch, within the clamp [0.5, 1.5].
    const double scale = x.radii_mm[0] / m.radii_mm[0];
    EXPECT_GE(scale, 0.5);
    EXPECT_LE(scale, 1.5);
    for (size_t k = 0; k < m.radii_mm.size(); ++k)
      EXPECT_NEAR(x.radii_mm[k] / m.radii_mm[k], scale, 1e-9) << m.name;
    if (m.parent.empty()) {
      EXPECT_EQ(x.points_mm.front(), m.points_mm.front()) << "the root is held by the introducer";
      continue;
    }
    // Length: the chord from the first point scales by one factor; the turn is a rotation of it.
    const Vec3 chord_m = m.points_mm.back() - m.points_mm.front();
    const Vec3 chord_x = x.points_mm.back() - x.points_mm.front();
    const double length_scale = chord_x.norm() / chord_m.norm();
    EXPECT_GE(length_scale, 0.5);
    EXPECT_LE(length_scale, 1.5);
    EXPECT_LT(Angle(chord_m, chord_x) * 180 / 3.14159265358979, 6 * 5.0) << m.name;  // 6 sd
  }
  EXPECT_GT(moved_mm, 1.0) << "a perturbation that moves nothing";
  EXPECT_GT(differs_mm, 0.5) << "another seed, the same phantom";
  // A valid tree (every invariant: children inside their parents, the insertion inside).
  EXPECT_NO_THROW(VesselTree tree(a));
}

TEST(VesselPerturbation, AChildStillLeavesItsParentWhereItDid) {
  const VesselSpec model = testing::YBifurcation(40);
  VesselPerturbation p;
  p.radius_scale_sd = 0.2;
  p.angle_sd_deg = 10;
  p.length_scale_sd = 0.2;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    p.seed = seed;
    const VesselTree tree(PerturbVessel(model, p));  // throws if a child left its parent
    EXPECT_EQ(tree.branches().size(), model.branches.size());
  }
}

}  // namespace
}  // namespace gw::sim
