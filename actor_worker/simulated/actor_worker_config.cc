#include "actor_worker/simulated/actor_worker_config.h"

#include "sim_core/physics/sim_config.h"

namespace gw::actor {

void CheckActorWorkerConfig(const gw::config::ActorWorkerConfig& config,
                            gw::config::ConfigChecker& checker) {
  gw::sim::CheckSimConfig(config.sim(), "sim.", checker);
}

}  // namespace gw::actor
