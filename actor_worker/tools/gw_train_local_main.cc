// gw-train-local: trains the navigation controller in one process
// (actor_worker/local/local_trainer.h): N simulated environments on threads plus the learner, on
// the task and simulator of the configs, writing a run directory that --resume continues.
//
//   gw-train-local [--config learner.pbtxt] [--actor-config actor_worker.pbtxt]
//                  [--run-dir DIR | --resume DIR] [--environments N] [--max-wall-s S]
//                  [--max-env-steps N] [--stop-at-success R]
// Ctrl-C (SIGINT) or SIGTERM: writes a final checkpoint and exits 0.
// Exit codes: 0 done, 1 runtime error, 2 usage or config error.
#include <google/protobuf/util/message_differencer.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <iostream>
#include <thread>

#include "actor_worker/local/local_trainer.h"
#include "actor_worker/simulated/actor_worker_config.h"
#include "actor_worker/simulated/sim_wire_environment.h"
#include "actor_worker/task/navigation_task.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/learner.pb.h"
#include "learner/learning/learner.h"
#include "learner/learning/learner_config.h"
#include "sim_core/anatomy/vessel_file.h"

namespace {

using gw::deploy::UsageError;

std::string DefaultRunDir() {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return std::string("runs/train-") + stamp;
}

int Run(const gw::deploy::CommandLine& cli) {
  gw::config::LearnerConfig learner;
  if (gw::deploy::LoadProcessConfig(cli, "learner", &learner, [&](gw::config::ConfigChecker& c) {
        gw::learner::CheckLearnerConfig(learner, c);
      }) == gw::deploy::ConfigAction::kPrinted) {
    return 0;
  }
  gw::config::ActorWorkerConfig actor;
  gw::config::LoadConfigFile(cli.Get("actor-config"), &actor, [&](gw::config::ConfigChecker& c) {
    gw::actor::CheckActorWorkerConfig(actor, c);
  });
  if (!google::protobuf::util::MessageDifferencer::Equals(learner.task(), actor.task())) {
    throw UsageError("the task blocks of " + cli.Get("config") + " and " + cli.Get("actor-config") +
                     " differ: learner and actors must run one task");
  }
  const bool resume = cli.IsSet("resume");
  if (resume && cli.IsSet("run-dir")) throw UsageError("give --run-dir or --resume, not both");
  const std::string run_dir =
      resume ? cli.Get("resume") : (cli.IsSet("run-dir") ? cli.Get("run-dir") : DefaultRunDir());
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel(learner.task().vessel());

  gw::actor::LocalTrainerOptions o;
  o.learner = learner;
  o.exploration.noise_sigma = actor.exploration().noise_sigma_fraction();
  o.exploration.random_action_probability = actor.exploration().random_action_probability();
  o.environments = static_cast<int>(cli.GetInt("environments", 1, 64));
  o.make_environment = [&](int index) {
    return gw::actor::MakeSimNavigationTask(actor.task(), actor.sim(), vessel,
                                            actor.seed() * 7777 + static_cast<uint64_t>(index + 1));
  };
  gw::learner::TaskActionLimits(learner.task(), &o.action_low, &o.action_high);
  o.run_dir = run_dir;
  o.resume = resume;
  o.effective_config_text = "# learner\n" + gw::config::ConfigToText(learner) +
                            "\n# actor_worker\n" + gw::config::ConfigToText(actor);
  if (cli.IsSet("max-wall-s")) o.max_wall_s = cli.GetDouble("max-wall-s");
  if (cli.IsSet("max-env-steps")) o.max_env_steps = cli.GetInt("max-env-steps", 1, INT64_MAX);
  if (cli.IsSet("stop-at-success")) o.stop_at_success_rate = cli.GetDouble("stop-at-success");
  o.stop_requested = [] { return gw::deploy::ShutdownSignal::Requested(); };
  o.progress_period_s = cli.GetDouble("progress-period-s");
  o.seed = learner.seed();

  const gw::actor::LocalTrainingResult r = gw::actor::TrainLocally(o);
  spdlog::info("done: {} training env steps, {} updates, {:.0f} s in total; run dir {}",
               r.training_env_steps, r.updates, r.wall_s, run_dir);
  if (r.first_success_90_wall_s >= 0) {
    spdlog::info("first evaluation >= 90 % success: {:.0f} s, {} env steps",
                 r.first_success_90_wall_s, r.first_success_90_env_steps);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-train-local",
                              "Trains the navigation controller in one process (DDPG + HER).");
  gw::deploy::AddProcessFlags(cli, "learner");
  cli.AddFlag("actor-config", "FILE", "actor config: task, simulator and exploration",
              gw::deploy::DefaultConfigPath("actor_worker"));
  cli.AddFlag("run-dir", "DIR", "new run directory (default runs/train-<time>)", "");
  cli.AddFlag("resume", "DIR", "continue the run in DIR from its newest checkpoint", "");
  cli.AddFlag("environments", "N", "simulated environments (threads)",
              std::to_string(std::max(1u, std::thread::hardware_concurrency())));
  cli.AddFlag("max-wall-s", "S", "stop after S seconds of this invocation", "");
  cli.AddFlag("max-env-steps", "N", "stop after N training env steps in total", "");
  cli.AddFlag("stop-at-success", "R", "stop once an evaluation round reaches success rate R", "");
  cli.AddFlag("progress-period-s", "S", "seconds between progress lines", "10");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-train-local", -1, cli.Get("log-level"));
    gw::deploy::ShutdownSignal::Install();
    return Run(cli);
  });
}
