// Counts heap allocations of a test binary: linking this library replaces the global operator
// new with one that counts while counting is on. Only for the tests that assert "no allocation
// in the hot path"; one binary per such test.
#pragma once

namespace gw::testing {

void StartCountingAllocations();
// Stops counting; returns the allocations since StartCountingAllocations().
long StopCountingAllocations();

}  // namespace gw::testing
