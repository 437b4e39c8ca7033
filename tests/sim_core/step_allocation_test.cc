// No allocation inside the step loop: after a warm-up, control steps on the liver model (in
// contact, inserting, retracting, rotating) make no heap allocation at all with the default
// band solver (LAPACK). Counted by tests/support/allocation_counter: a counting malloc, which
// sees what LAPACK and CHOLMOD allocate inside their shared libraries, as the CHOLMOD run shows.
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
  ASSERT_EQ(gw::testing::ProbeAllocations(), 3) << "the counter is blind";
  gw::testing::StartCountingAllocations();
  for (int k = 0; k < 100; ++k) {
    sim.Step(Action{k % 8 < 4 ? 6.0 : -6.0, k % 20 < 12 ? 8.0 : -8.0});
  }
  EXPECT_EQ(gw::testing::StopCountingAllocations(), 0);
  EXPECT_GT(sim.state().inserted_mm, 60.0);
}

// CHOLMOD allocates its factor's workspace inside libcholmod on every numeric factorisation:
// the counter must see those allocations, or it would be blind to a shared library's mallocs.
TEST(StepAllocation, TheCounterSeesAllocationsInsideSharedLibraries) {
  const VesselTree liver(PorcineLiverV1());
  gw::config::SimConfig config = testing::DefaultSimConfig();
  config.mutable_stepper()->set_linear_solver(gw::config::StepperConfig::CHOLMOD);
  Simulator sim(config, liver, 1.0 / 7.5);
  for (int k = 0; k < 20; ++k) sim.Step(Action{2.0, 10.0});
  gw::testing::StartCountingAllocations();
  for (int k = 0; k < 5; ++k) sim.Step(Action{2.0, 10.0});
  EXPECT_GT(gw::testing::StopCountingAllocations(), 0);
}

}  // namespace
}  // namespace gw::sim
