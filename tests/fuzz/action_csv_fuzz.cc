// Fuzz target: the action CSV of gw-sim run --actions. A bad file must end in ActionCsvError
// naming the line; what it accepts is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sim_core/control/action_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    for (const gw::sim::Action& a : gw::sim::ParseActionCsv(
             std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv")) {
      if (!std::isfinite(a.rotation_rad_s) || !std::isfinite(a.translation_mm_s)) __builtin_trap();
    }
  } catch (const gw::sim::ActionCsvError&) {
  }
  return 0;
}
