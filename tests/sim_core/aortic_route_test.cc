// aortic_route_v1, the long-insertion model: its anatomy at the scale aortic_route.h states
// (route length, lumen radii, the branches off the aorta), and a wire pushed 900 mm in from the
// groin, with max_inserted_length_mm at 1,500: it follows the aorta past the renal arteries
// into the thoracic aorta, every node inside the lumen and finite, the number of simulated
// nodes growing with the insertion.
#include "sim_core/anatomy/aortic_route.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "sim_core/anatomy/built_in_vessels.h"
#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/physics/simulator.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

TEST(AorticRoute, IsABuiltInTreeAtAnatomicalScale) {
  const VesselTree tree = LoadVessel("aortic_route_v1");
  EXPECT_EQ(tree.name(), "aortic_route_v1");
  const std::vector<std::string> names = BuiltInVesselNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "aortic_route_v1"), names.end());
  const int leg = tree.BranchIndex("right_iliofemoral");
  const int aorta = tree.BranchIndex("aorta");
  ASSERT_GE(leg, 0);
  ASSERT_GE(aorta, 0);
  EXPECT_EQ(tree.parent_of(aorta), leg);
  EXPECT_EQ(tree.insertion().branch, "right_iliofemoral");
  // From the groin to the aortic root along the centrelines.
  const double route_mm = tree.BranchLength(leg) + tree.BranchLength(aorta);
  EXPECT_GT(route_mm, 1000);
  EXPECT_LT(route_mm, 1100);
  for (const std::string name :
       {"left_iliac", "right_renal", "left_renal", "superior_mesenteric", "coeliac_trunk",
        "left_subclavian", "left_common_carotid", "brachiocephalic"}) {
    const int b = tree.BranchIndex(name);
    ASSERT_GE(b, 0) << name;
    EXPECT_EQ(tree.parent_of(b), name == "left_iliac" ? leg : aorta) << name;
  }
  EXPECT_FALSE(tree.branches()[tree.BranchIndex("left_iliac")].navigable);
  // Lumen radii: a 4 mm femoral artery, an aorta of 8-14 mm.
  const auto& leg_radii = tree.branches()[leg].radii_mm;
  EXPECT_DOUBLE_EQ(leg_radii.front(), 4.0);
  const auto& aorta_radii = tree.branches()[aorta].radii_mm;
  EXPECT_GE(*std::min_element(aorta_radii.begin(), aorta_radii.end()), 8.0);
  EXPECT_LE(*std::max_element(aorta_radii.begin(), aorta_radii.end()), 14.0);
}

TEST(AorticRoute, AWirePushedNineHundredMillimetresInFollowsTheAorta) {
  const VesselTree tree(AorticRouteV1());
  auto config = testing::DefaultSimConfig();
  config.set_max_inserted_length_mm(1500);
  Simulator sim(config, tree, 1.0 / 7.5);
  const int aorta = tree.BranchIndex("aorta");
  int nodes_at_200_mm = 0;
  double worst_margin_mm = 1e9;
  for (int step = 0; step < 2000 && sim.state().inserted_mm < 900; ++step) {
    // Pushed at full speed, turned slowly so the angled tip does not hold on one wall.
    ASSERT_NO_THROW(sim.Step(Action{step % 40 < 20 ? 1.0 : -1.0, 10.0})) << "step " << step;
    const RodState& s = sim.state();
    if (nodes_at_200_mm == 0 && s.inserted_mm >= 200) nodes_at_200_mm = s.num_active;
    for (int i = 0; i < s.num_active - 2; ++i) {
      ASSERT_TRUE(s.x_mm[i].allFinite()) << "step " << step << " node " << i;
      worst_margin_mm =
          std::min(worst_margin_mm, tree.QueryNear(s.segment[i], s.x_mm[i]).margin_mm);
    }
  }
  const RodState& s = sim.state();
  ASSERT_GE(s.inserted_mm, 900) << "the wire stalled on the way";
  EXPECT_GT(worst_margin_mm, -0.1) << "a node left the lumen by more than 0.1 mm";
  // Past the renal arteries (z 100-120 mm) and the coeliac trunk, in the thoracic aorta or
  // beyond: on the aorta or one of its branches, well above the bifurcation.
  EXPECT_GT(s.x_mm[0].z(), 300.0);
  EXPECT_TRUE(tree.IsAncestorOrSelf(aorta, sim.output().tip_branch))
      << tree.branches()[sim.output().tip_branch].name;
  // The simulated part grows with the insertion: 4.5 times the length, about as many more
  // nodes (the tip's fine edges are a fixed count).
  EXPECT_GT(s.num_active, 3 * nodes_at_200_mm);
  RecordProperty("nodes_at_900_mm", std::to_string(s.num_active));
  RecordProperty("worst_margin_mm", std::to_string(worst_margin_mm));
}

}  // namespace
}  // namespace gw::sim
