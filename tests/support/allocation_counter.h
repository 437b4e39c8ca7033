// Counts heap allocations of a test binary, for the tests that assert "no allocation in the hot
// path"; one binary per such test. Linking this library puts a counting malloc in front of
// glibc's, so it sees operator new (which calls malloc), Eigen's aligned allocations, and what
// LAPACK and CHOLMOD allocate inside their shared libraries: every malloc, calloc, realloc and
// aligned allocation of every thread while counting is on. Under AddressSanitizer, whose own
// allocator replaces malloc, it counts through the sanitizer's allocation hook instead.
#pragma once

namespace gw::testing {

void StartCountingAllocations();
// Stops counting; returns the allocations since StartCountingAllocations().
long StopCountingAllocations();

// The self-check every allocation test makes first: counts one malloc, one operator new and one
// posix_memalign (Eigen's aligned path) and returns what the counter saw, 3 unless it is blind.
long ProbeAllocations();

}  // namespace gw::testing
