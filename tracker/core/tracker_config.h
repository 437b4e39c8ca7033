// Loading and cross-field rules of the tracker configuration (idl/config/tracker.proto).
#pragma once

#include "idl/config/config_loader.h"
#include "idl/config/tracker.pb.h"

namespace gw::tracker {

void CheckTrackerConfig(const gw::config::TrackerConfig& config,
                        gw::config::ConfigChecker& checker);

}  // namespace gw::tracker
