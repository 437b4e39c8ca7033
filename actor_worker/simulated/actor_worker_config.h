// Loading and cross-field rules of an actor's configuration (idl/config/actor_worker.proto).
#pragma once

#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"

namespace gw::actor {

void CheckActorWorkerConfig(const gw::config::ActorWorkerConfig& config,
                            gw::config::ConfigChecker& checker);

}  // namespace gw::actor
