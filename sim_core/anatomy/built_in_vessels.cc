#include "sim_core/anatomy/built_in_vessels.h"

#include "sim_core/anatomy/aortic_route.h"
#include "sim_core/anatomy/porcine_liver.h"

namespace gw::sim {

std::optional<VesselSpec> BuiltInVessel(const std::string& name) {
  if (name == "porcine_liver_v1") return PorcineLiverV1();
  if (name == "porcine_liver_v2") return PorcineLiverV2();
  if (name == "aortic_route_v1") return AorticRouteV1();
  return std::nullopt;
}

std::vector<std::string> BuiltInVesselNames() {
  return {"porcine_liver_v1", "porcine_liver_v2", "aortic_route_v1"};
}

}  // namespace gw::sim
