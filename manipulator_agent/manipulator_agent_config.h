// Loading and cross-field rules of the manipulator agent configuration
// (idl/config/manipulator_agent.proto). These are safety limits: checked strictly, never
// widened.
#pragma once

#include "idl/config/config_loader.h"
#include "idl/config/manipulator_agent.pb.h"

namespace gw::manipulator {

void CheckManipulatorAgentConfig(const gw::config::ManipulatorAgentConfig& config,
                                 gw::config::ConfigChecker& checker);

}  // namespace gw::manipulator
