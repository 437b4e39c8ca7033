// Fuzz target: the vessel centreline-tree JSON loader, and the tree built from what it accepts.
// A bad file must end in VesselError naming the place, never in a crash or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/anatomy/vessel_tree.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gw::sim::VesselSpec spec = gw::sim::ParseVesselJson(text, "fuzz.json");
    const gw::sim::VesselTree tree(spec);
    // What it accepted must write and read back.
    gw::sim::ParseVesselJson(gw::sim::VesselToJson(spec), "fuzz.json (written)");
  } catch (const gw::sim::VesselError&) {
  }
  return 0;
}
