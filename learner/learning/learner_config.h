// Loading and cross-field rules of the learner configuration (idl/config/learner.proto).
#pragma once

#include <string>

#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"

namespace gw::learner {

void CheckLearnerConfig(const gw::config::LearnerConfig& config,
                        gw::config::ConfigChecker& checker);

}  // namespace gw::learner
