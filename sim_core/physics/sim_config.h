// Cross-field rules of the simulator configuration (idl/config/sim.proto) that a per-field
// range cannot express, e.g. a tip shorter than the wire.
#pragma once

#include <string>

#include "idl/config/config_loader.h"
#include "idl/config/sim.pb.h"

namespace gw::sim {

// `prefix` is the path of the SimConfig inside its root config ("sim." in an actor config).
void CheckSimConfig(const gw::config::SimConfig& config, const std::string& prefix,
                    gw::config::ConfigChecker& checker);

}  // namespace gw::sim
