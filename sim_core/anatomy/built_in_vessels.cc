#include "sim_core/anatomy/built_in_vessels.h"

#include "sim_core/anatomy/aortic_route.h"
#include "sim_core/anatomy/porcine_liver.h"

namespace gw::sim {
namespace {

// The one list of built-in models: a name and what builds it.
struct BuiltIn {
  const char* name;
  VesselSpec (*make)();
};
constexpr BuiltIn kBuiltIns[] = {
    {"porcine_liver_v1", PorcineLiverV1},
    {"porcine_liver_v2", PorcineLiverV2},
    {"aortic_route_v1", AorticRouteV1},
};

}  // namespace

std::optional<VesselSpec> BuiltInVessel(const std::string& name) {
  for (const BuiltIn& b : kBuiltIns) {
    if (name == b.name) return b.make();
  }
  return std::nullopt;
}

std::vector<std::string> BuiltInVesselNames() {
  std::vector<std::string> names;
  for (const BuiltIn& b : kBuiltIns) names.emplace_back(b.name);
  return names;
}

}  // namespace gw::sim
