// Uniform01: a double in [0, 1) from the top 53 bits of one mt19937_64 draw. The standard
// library's distributions are implementation-defined; this is the same everywhere, so seeded
// runs (networks, HER sampling, exploration, targets) reproduce on any toolchain.
#pragma once

#include <random>

namespace gw::learner {

inline double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

}  // namespace gw::learner
