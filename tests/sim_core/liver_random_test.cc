// 10,000 control steps of random actions on the porcine liver model: nothing non-finite, no
// node outside the lumen by more than 0.1 mm, no node tracked into a vessel it could only
// reach by tunnelling (each node's segment moves along the vessel graph by at most a few hops
// per step), and the step never throws.
#include <gtest/gtest.h>

#include <random>

#include "sim_core/anatomy/porcine_liver.h"
#include "sim_core/physics/simulator.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

TEST(LiverRandom, TenThousandRandomStepsStayFiniteInsideAndConnected) {
  const VesselTree liver(PorcineLiverV1());
  auto config = testing::DefaultSimConfig();
  Simulator sim(config, liver, 1.0 / 7.5);
  std::mt19937_64 rng(11);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  // Where each node starts: the segments of the placed wire (free nodes), the insertion
  // segment for those still in the introducer.
  std::vector<int> previous(sim.wire().num_nodes(), liver.insertion_segment());
  for (int i = 0; i < sim.state().num_active - 2; ++i) previous[i] = sim.state().segment[i];
  double worst_margin = 1e9;
  int worst_hops = 0;
  std::vector<int> branches_visited(liver.branches().size(), 0);
  for (int step = 0; step < 10000; ++step) {
    // Zero-mean insertion noise with a slow push: the wire explores, retracts, rotates.
    const Action action{uniform(-6.28, 6.28), uniform(-10, 10) + (step % 600 < 300 ? 2 : -2)};
    ASSERT_NO_THROW(sim.Step(action)) << "step " << step;
    const RodState& s = sim.state();
    const int free_nodes = s.num_active - 2;
    for (int i = 0; i < free_nodes; ++i) {
      ASSERT_TRUE(s.x_mm[i].allFinite()) << "step " << step << " node " << i;
      // The lumen near the node: its tracked tube and the adjacent ones (a union of tubes).
      const double margin = liver.QueryNear(s.segment[i], s.x_mm[i]).margin_mm;
      worst_margin = std::min(worst_margin, margin);
      const int hops = liver.Hops(previous[i], s.segment[i], 12);
      ASSERT_GE(hops, 0) << "node " << i << " jumped between unconnected segments at step "
                         << step;
      worst_hops = std::max(worst_hops, hops);
      previous[i] = s.segment[i];
    }
    for (int i = free_nodes; i < sim.wire().num_nodes(); ++i) {
      previous[i] = liver.insertion_segment();
    }
    ++branches_visited[sim.output().tip_branch];
  }
  EXPECT_GT(worst_margin, -0.1) << "a node left the lumen by more than 0.1 mm";
  // A node moves at most ~1.4 mm per control step; segments are ~2 mm long, so a handful of
  // hops (more at junctions, where segments of two branches interleave) is the most.
  EXPECT_LE(worst_hops, 8);
  RecordProperty("worst_margin_mm", std::to_string(worst_margin));
}

}  // namespace
}  // namespace gw::sim
