// No allocation inside the step loop: after a warm-up, control steps on the liver model (in
// contact, inserting, retracting, rotating) make no heap allocation at all. Counted by
// tests/support/allocation_counter (a counting global operator new).
#include <gtest/gtest.h>

#include "sim_core/anatomy/porcine_liver.h"
#include "sim_core/physics/simulator.h"
#include "tests/sim_core/sim_fixtures.h"
#include "tests/support/allocation_counter.h"

namespace gw::sim {
namespace {

TEST(StepAllocation, ControlStepsAllocateNothing) {
  const VesselTree liver(PorcineLiverV1());
  Simulator sim(testing::DefaultSimConfig(), liver, 1.0 / 7.5);
  // Warm-up: in, past the trifurcation, and back a little (nodes emerge and withdraw).
  for (int k = 0; k < 80; ++k) sim.Step(Action{2.0, 10.0});
  for (int k = 0; k < 10; ++k) sim.Step(Action{-2.0, -10.0});
  gw::testing::StartCountingAllocations();
  for (int k = 0; k < 100; ++k) {
    sim.Step(Action{k % 8 < 4 ? 6.0 : -6.0, k % 20 < 12 ? 8.0 : -8.0});
  }
  EXPECT_EQ(gw::testing::StopCountingAllocations(), 0);
  EXPECT_GT(sim.state().inserted_mm, 60.0);
}

}  // namespace
}  // namespace gw::sim
