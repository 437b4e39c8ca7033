// The vessel models built into the binaries, by name: "porcine_liver_v1", "porcine_liver_v2"
// (porcine_liver.h, the navigation task's) and "aortic_route_v1" (aortic_route.h, the
// long-insertion case). Anything else a vessel name can mean is a JSON file (vessel_file.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim_core/anatomy/vessel_tree.h"

namespace gw::sim {

// The built-in model of that name, or nullopt.
std::optional<VesselSpec> BuiltInVessel(const std::string& name);

// Every built-in name, in the order above.
std::vector<std::string> BuiltInVesselNames();

}  // namespace gw::sim
