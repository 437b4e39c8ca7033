// gw-eval: the evaluation report of a trained policy (actor_worker/task/evaluation_report.h):
// N noise-free episodes per main branch of the vessel tree; prints the per-branch table (like
// the paper's Table 1) and a second one splitting each branch's success by target site (the
// vein's trunk or a side branch), writes both CSVs (evaluation.csv per branch, episodes.csv per
// episode) and a picture of the tip trajectories (like its Fig. 5). An episode the simulator
// cannot finish is listed with its reason (and in unfinished.csv), not in the tables. Then,
// unless --probe-max-steps is 0, the steering probe (sim_core/probes/steer_to_branch.h) runs into
// every navigable branch and a third table (reachable.csv) splits the success by whether the
// probe reached within the success radius of the target: the paper's targets were "reachable
// by hand", ours are every navigable branch.
//
//   gw-eval --run-dir DIR [--checkpoint FILE] [--targets-per-branch N] [--out DIR]
//           [--actor-config FILE] [--seed S] [--probe-max-steps N]
// The policy is the newest checkpoint of the run (or --checkpoint); task and simulator come
// from the actor config (default: the run dir's actor_config.pbtxt, which deploy/cluster.sh
// writes, else the built-in one). Exit codes: 0 done, 1 error, 2 usage.
#include <spdlog/spdlog.h>

#include <iostream>

#include "actor_worker/simulated/actor_worker_config.h"
#include "actor_worker/simulated/sim_wire_environment.h"
#include "actor_worker/task/evaluation_report.h"
#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "learner/learning/checkpoint.h"
#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/probes/steer_to_branch.h"

namespace {

using gw::deploy::UsageError;

int Run(const gw::deploy::CommandLine& cli) {
  std::filesystem::path checkpoint_path;
  if (cli.IsSet("checkpoint")) {
    checkpoint_path = cli.Get("checkpoint");
  } else {
    if (!cli.IsSet("run-dir")) throw UsageError("give --run-dir or --checkpoint");
    const auto all = gw::learner::ListCheckpoints(cli.Get("run-dir"));
    if (all.empty()) throw UsageError(cli.Get("run-dir") + " holds no checkpoint");
    checkpoint_path = all.front();
  }
  const std::filesystem::path out =
      cli.IsSet("out") ? std::filesystem::path(cli.Get("out"))
                       : (cli.IsSet("run-dir") ? std::filesystem::path(cli.Get("run-dir")) / "eval"
                                               : std::filesystem::path("gw-eval-out"));
  std::filesystem::create_directories(out);
  const gw::learner::PolicySnapshot snapshot =
      gw::learner::PolicyFromCheckpoint(gw::learner::ReadCheckpointFile(checkpoint_path));
  // The run's own actor config (deploy/cluster.sh records it) unless one is given: a policy
  // trained under one view or vessel is meaningless under another.
  std::string actor_config = cli.Get("actor-config");
  if (!cli.IsSet("actor-config") && cli.IsSet("run-dir")) {
    const auto recorded = std::filesystem::path(cli.Get("run-dir")) / "actor_config.pbtxt";
    if (std::filesystem::exists(recorded)) actor_config = recorded.string();
  }
  spdlog::info("actor config {}", actor_config);
  gw::config::ActorWorkerConfig actor;
  gw::config::LoadConfigFile(actor_config, &actor, [&](gw::config::ConfigChecker& c) {
    gw::actor::CheckActorWorkerConfig(actor, c);
  });
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel(actor.task().vessel());
  auto task = gw::actor::MakeSimNavigationTask(actor.task(), actor.sim(), vessel, actor.seed());
  if (!(task->dims().observation == snapshot.observation_dim() &&
        task->dims().goal_input == snapshot.goal_dim())) {
    throw UsageError("the policy of " + checkpoint_path.string() +
                     " was trained on another observation layout than this actor config's");
  }
  gw::learner::Policy policy(snapshot);
  const int per_branch = static_cast<int>(cli.GetInt("targets-per-branch", 1, 100000));
  spdlog::info("evaluating policy v{} ({}) on {}: {} targets per main branch", snapshot.version,
               checkpoint_path.filename().string(), vessel.name(), per_branch);
  auto last = std::chrono::steady_clock::now();
  const gw::actor::EvaluationReport report = gw::actor::EvaluatePolicy(
      task.get(), &policy, per_branch, static_cast<uint64_t>(cli.GetInt("seed", 0, INT64_MAX)),
      [&](int done, int total) {
        const auto now = std::chrono::steady_clock::now();
        if (done == total || now - last > std::chrono::seconds(5)) {
          spdlog::info("{}/{} episodes", done, total);
          last = now;
        }
      });
  std::cout << gw::actor::FormatReportTable(report) << "\n"
            << gw::actor::FormatTargetSiteTable(report, vessel);
  if (!report.unfinished.empty()) std::cout << "\n" << gw::actor::FormatUnfinished(report, vessel);
  gw::actor::WriteReportCsv(report, out / "evaluation.csv");
  gw::actor::WriteEpisodesCsv(report, vessel, out / "episodes.csv");
  gw::actor::WriteUnfinishedCsv(report, vessel, out / "unfinished.csv");
  gw::actor::DrawReportTrajectories(report, vessel, out / "trajectories.png");
  spdlog::info("wrote {}, {} and {}", (out / "evaluation.csv").string(),
               (out / "episodes.csv").string(), (out / "trajectories.png").string());

  const int probe_steps = static_cast<int>(cli.GetInt("probe-max-steps", 0, 100000));
  if (probe_steps == 0) return 0;
  spdlog::info("steering probe into every navigable branch, at most {} steps each", probe_steps);
  std::vector<std::string> failed;
  const gw::sim::ActionLimits limits{actor.task().max_rotation_speed_rad_s(),
                                     actor.task().max_translation_speed_mm_s()};
  const std::vector<gw::sim::Vec3> reached = gw::sim::ProbeReachedTipPoints(
      actor.sim(), vessel, 1.0 / actor.task().control_frequency_hz(), limits, probe_steps, &failed);
  for (const std::string& branch : failed) {
    spdlog::warn("the probe's simulation failed in {}: its targets count as not reached", branch);
  }
  const gw::actor::ReachableSplit split =
      gw::actor::SplitByProbeReach(report, reached, actor.task().success_radius_mm());
  std::cout << "\nsuccess by whether the steering probe reached within "
            << actor.task().success_radius_mm() << " mm of the target\n"
            << gw::actor::FormatReachableTable(report, split);
  gw::actor::WriteReachableCsv(report, split, out / "reachable.csv");
  spdlog::info("wrote {}", (out / "reachable.csv").string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-eval", "Evaluates a trained policy per main branch.");
  cli.AddFlag("run-dir", "DIR", "run directory whose newest checkpoint is evaluated", "");
  cli.AddFlag("checkpoint", "FILE", "a checkpoint file instead", "");
  cli.AddFlag("actor-config", "FILE",
              "actor config: task and simulator (default: RUN_DIR/actor_config.pbtxt if there)",
              gw::deploy::DefaultConfigPath("actor_worker"));
  cli.AddFlag("targets-per-branch", "N", "noise-free episodes per main branch", "50");
  cli.AddFlag("seed", "S", "seed of the targets", "2022");
  cli.AddFlag("out", "DIR", "output folder (default RUN_DIR/eval)", "");
  cli.AddFlag("probe-max-steps", "N",
              "steering probe's control steps per branch for the probe-reachable split (0: none)",
              "600");
  cli.AddFlag("log-level", "LEVEL", std::string(gw::deploy::kLogLevels), "info");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-eval", -1, cli.Get("log-level"));
    return Run(cli);
  });
}
