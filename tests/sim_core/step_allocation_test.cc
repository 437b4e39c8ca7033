// No allocation inside the step loop: after a warm-up, control steps on the liver model (in
// contact, inserting, retracting, rotating) make no heap allocation at all. Counted by
// replacing the global operator new of this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim_core/porcine_liver.h"
#include "sim_core/simulator.h"
#include "tests/sim_core/sim_fixtures.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace gw::sim {
namespace {

TEST(StepAllocation, ControlStepsAllocateNothing) {
  const VesselTree liver(PorcineLiverV1());
  Simulator sim(testing::DefaultSimConfig(), liver, 1.0 / 7.5);
  // Warm-up: in, past the trifurcation, and back a little (nodes emerge and withdraw).
  for (int k = 0; k < 80; ++k) sim.Step(Action{2.0, 10.0});
  for (int k = 0; k < 10; ++k) sim.Step(Action{-2.0, -10.0});
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 100; ++k) {
    sim.Step(Action{k % 8 < 4 ? 6.0 : -6.0, k % 20 < 12 ? 8.0 : -8.0});
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(sim.state().inserted_mm, 60.0);
}

}  // namespace
}  // namespace gw::sim
