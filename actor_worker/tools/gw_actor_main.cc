// gw-actor: one actor process (actor_worker/node/actor_node.h): a simulator instance running the
// navigation task with the newest policy weights from the learner, streaming its episodes over
// DDS, heartbeating, obeying ActorControl, running evaluation episodes on request.
//
//   gw-actor --actor-id N [--config actor_worker.pbtxt] [--domain N] [--transport PROFILE]
// SIGINT / SIGTERM: ends the running episode, says it is stopping, exits 0.
// Exit codes: 0 done, 1 runtime error, 2 usage or config error.
#include <spdlog/spdlog.h>

#include <iostream>

#include "actor_worker/node/actor_node.h"
#include "actor_worker/simulated/actor_worker_config.h"
#include "actor_worker/simulated/sim_wire_environment.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/shutdown_signal.h"
#include "sim_core/anatomy/vessel_file.h"

namespace {

using gw::deploy::UsageError;

int Run(const gw::deploy::CommandLine& cli) {
  gw::actor::ActorNodeOptions o;
  if (gw::deploy::LoadProcessConfig(cli, "actor_worker", &o.config,
                                    [&](gw::config::ConfigChecker& c) {
                                      gw::actor::CheckActorWorkerConfig(o.config, c);
                                    }) == gw::deploy::ConfigAction::kPrinted) {
    return 0;
  }
  if (!cli.IsSet("actor-id")) throw UsageError("--actor-id is required");
  o.actor_id = static_cast<uint32_t>(cli.GetInt("actor-id", 0, 1 << 20));
  if (cli.IsSet("max-episodes")) o.max_training_episodes = cli.GetInt("max-episodes", 0, INT64_MAX);
  o.simulation_nice = static_cast<int>(cli.GetInt("sim-nice", 0, 19));
  o.stop_requested = [] { return gw::deploy::ShutdownSignal::Requested(); };
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel(o.config.task().vessel());
  gw::actor::RunActorNode(
      o, gw::actor::MakeSimNavigationTask(o.config.task(), o.config.sim(), vessel,
                                          gw::actor::ActorTaskSeed(o.config.seed(), o.actor_id)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-actor",
                              "An actor process: simulator + task + policy, streaming episodes.");
  gw::deploy::AddProcessFlags(cli, "actor_worker");
  cli.AddFlag("actor-id", "N", "this actor's id, unique in the cluster", "");
  cli.AddFlag("max-episodes", "N", "stop after N training episodes were sent", "");
  cli.AddFlag("sim-nice", "N", "nice value of the simulation thread only (0-19)", "0");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    const int id =
        cli.IsSet("actor-id") ? static_cast<int>(cli.GetInt("actor-id", 0, 1 << 20)) : -1;
    gw::deploy::InitLogging("gw-actor", id, cli.Get("log-level"));
    gw::deploy::ShutdownSignal::Install();
    return Run(cli);
  });
}
