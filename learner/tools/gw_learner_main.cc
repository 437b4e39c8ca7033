// gw-learner: the learner process (learner/node/learner_node.h): DDPG + HER fed by actor processes
// over DDS, publishing policy weights, training stats and evaluation requests, writing a run
// directory that --resume continues (also after kill -9: from the newest checkpoint).
//
//   gw-learner [--config learner.pbtxt] [--domain N] [--transport PROFILE]
//              [--run-dir DIR | --resume DIR] [--max-wall-s S] [--stop-at-success R]
// SIGINT / SIGTERM: final checkpoint, ONNX export, exit 0.
// Exit codes: 0 done, 1 runtime error, 2 usage or config error.
#include <spdlog/spdlog.h>

#include <ctime>
#include <iostream>

#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/shutdown_signal.h"
#include "learner/learning/learner_config.h"
#include "learner/node/learner_node.h"

namespace {

using gw::deploy::UsageError;

std::string DefaultRunDir() {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return std::string("runs/cluster-") + stamp;
}

int Run(const gw::deploy::CommandLine& cli) {
  gw::learner::LearnerNodeOptions o;
  if (gw::deploy::LoadProcessConfig(cli, "learner", &o.config, [&](gw::config::ConfigChecker& c) {
        gw::learner::CheckLearnerConfig(o.config, c);
      }) == gw::deploy::ConfigAction::kPrinted) {
    return 0;
  }
  o.resume = cli.IsSet("resume");
  if (o.resume && cli.IsSet("run-dir")) throw UsageError("give --run-dir or --resume, not both");
  o.run_dir =
      o.resume ? cli.Get("resume") : (cli.IsSet("run-dir") ? cli.Get("run-dir") : DefaultRunDir());
  o.effective_config_text = "# learner\n" + gw::config::ConfigToText(o.config);
  if (cli.IsSet("max-wall-s")) o.max_wall_s = cli.GetDouble("max-wall-s");
  if (cli.IsSet("stop-at-success")) o.stop_at_success_rate = cli.GetDouble("stop-at-success");
  o.progress_period_s = cli.GetDouble("progress-period-s");
  o.stop_requested = [] { return gw::deploy::ShutdownSignal::Requested(); };
  const gw::learner::LearnerNodeResult r = gw::learner::RunLearnerNode(o);
  spdlog::info("done: {} training env steps, {} updates, {:.0f} s in total; run dir {}",
               r.training_env_steps, r.updates, r.wall_s, o.run_dir.string());
  if (r.first_success_90_wall_s >= 0) {
    spdlog::info("first evaluation >= 90 % success: {:.0f} s, {} env steps",
                 r.first_success_90_wall_s, r.first_success_90_env_steps);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-learner",
                              "The learner process: DDPG + HER for the actors of one DDS domain.");
  gw::deploy::AddProcessFlags(cli, "learner");
  cli.AddFlag("run-dir", "DIR", "new run directory (default runs/cluster-<time>)", "");
  cli.AddFlag("resume", "DIR", "continue the run in DIR from its newest checkpoint", "");
  cli.AddFlag("max-wall-s", "S", "stop after S seconds of this invocation", "");
  cli.AddFlag("stop-at-success", "R", "stop once an evaluation round reaches success rate R", "");
  cli.AddFlag("progress-period-s", "S", "seconds between progress lines", "10");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-learner", -1, cli.Get("log-level"));
    gw::deploy::ShutdownSignal::Install();
    return Run(cli);
  });
}
