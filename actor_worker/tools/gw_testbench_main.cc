// gw-testbench: the testbench actor. Runs a trained policy on a bench (a real one, or gw-twin)
// through gw-tracker and gw-manipulator on the DDS domain: one control step per tracked frame,
// the observation built as in training from the tracked points and the manipulator's encoders,
// the outcome judged from the bench's own view (the back-projected tip, the branch the tracker
// names). A run directory like gw-eval's, plus a video per episode.
//
//   gw-testbench --policy live|FILE [--targets FILE | --targets-per-branch N] [--seed S]
//                [--run-dir D] [--confirm] [--videos all|failures|none] [--twin-run-dir D]
//                [--stream-to-learner] [--wait-s S] [--config F] [--domain N]
//
// --policy live takes the newest PolicyWeights of a learner on the domain, switched between
// episodes only; FILE is a checkpoint or an exported policy.onnx (OpenCV dnn). Between
// episodes the wire goes back to the start by itself, or, with --confirm, waits for the
// operator to put it there and confirm (a line on stdin: deploy/testbench.sh confirm).
// --twin-run-dir reads gw-twin's records for the report's truth and the latency to the device.
// --stream-to-learner sends the finished episodes as EpisodeChunks on gw/rl/BenchEpisodeChunk,
// which a learner ingests and counts apart from the simulated ones (off by default).
// Exit codes: 0 done (or stopped by SIGINT / SIGTERM, with what was done written), 1 error
// (no bench, no policy, the bench failed for --wait-s), 2 usage.
#include <poll.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "actor_worker/bench_node/dds_bench_io.h"
#include "actor_worker/bench_node/live_policy.h"
#include "actor_worker/testbench/bench_episode_video.h"
#include "actor_worker/testbench/bench_report.h"
#include "actor_worker/testbench/bench_targets.h"
#include "actor_worker/testbench/onnx_action_source.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/sample_stats.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/task_fingerprint.h"
#include "idl/dds/topics.h"
#include "learner/learning/checkpoint.h"
#include "learner/learning/learner.h"
#include "learner/wire/episode_chunks.h"
#include "sim_core/anatomy/vessel_file.h"

namespace {

using gw::deploy::UsageError;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// Waits until `ready` or the wait is over (false), checking every 100 ms and on a stop request.
bool WaitUntil(const std::function<bool()>& ready, double seconds) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(seconds));
  while (!ready()) {
    if (Clock::now() > until || gw::deploy::ShutdownSignal::Requested()) return false;
    gw::deploy::ShutdownSignal::WaitFor(std::chrono::milliseconds(100));
  }
  return true;
}

// A line on stdin (the operator's confirmation); false on end of input or a stop request.
bool WaitForConfirmation() {
  std::string line;
  while (!gw::deploy::ShutdownSignal::Requested()) {
    pollfd fd{STDIN_FILENO, POLLIN, 0};
    const int ready = ::poll(&fd, 1, 200);
    if (ready <= 0) continue;
    char c;
    const ssize_t n = ::read(STDIN_FILENO, &c, 1);
    if (n <= 0) return false;
    if (c == '\n') return true;
  }
  return false;
}

std::string TimeStamp() {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return stamp;
}

std::unique_ptr<gw::actor::ActionSource> LoadPolicyFile(const fs::path& path,
                                                        const gw::learner::EpisodeDims& dims,
                                                        const gw::sim::ActionLimits& limits) {
  if (path.extension() == ".onnx") {
    return std::make_unique<gw::actor::OnnxActionSource>(path, dims.observation + dims.goal_input,
                                                         limits);
  }
  fs::path file = path;
  if (fs::is_directory(path)) {  // a run directory: its newest checkpoint
    const auto all = gw::learner::ListCheckpoints(path);
    if (all.empty()) throw UsageError(path.string() + " holds no checkpoint");
    file = all.front();
  }
  const gw::learner::PolicySnapshot snapshot =
      gw::learner::PolicyFromCheckpoint(gw::learner::ReadCheckpointFile(file));
  if (snapshot.observation_dim() != dims.observation || snapshot.goal_dim() != dims.goal_input)
    throw UsageError("the policy of " + file.string() +
                     " was trained on another observation layout than this actor config's");
  return std::make_unique<gw::actor::PolicyActionSource>(
      snapshot, file.string() + " (policy version " + std::to_string(snapshot.version) + ")");
}

int Run(const gw::deploy::CommandLine& cli) {
  gw::config::ActorWorkerConfig config;
  if (gw::deploy::LoadProcessConfig(cli, "actor_worker", &config) ==
      gw::deploy::ConfigAction::kPrinted)
    return 0;
  if (!cli.IsSet("policy")) throw UsageError("--policy live|FILE is required");
  if (cli.IsSet("targets") && cli.IsSet("targets-per-branch"))
    throw UsageError("give --targets or --targets-per-branch, not both");
  const std::string videos = cli.Get("videos");
  if (videos != "all" && videos != "failures" && videos != "none")
    throw UsageError("--videos expects all, failures or none, got '" + videos + "'");
  const double wait_s = cli.GetDouble("wait-s");
  if (!(wait_s > 0)) throw UsageError("--wait-s must be > 0");
  const bool confirm = cli.GetSwitch("confirm");
  const bool stream = cli.GetSwitch("stream-to-learner");

  const gw::sim::VesselTree vessel = gw::sim::LoadVessel(config.task().vessel());
  const gw::config::TaskConfig& trained_task = config.task();
  // The bench's delay is the tracker's real one: the task must not add the simulated one.
  gw::config::TaskConfig bench_task = trained_task;
  bench_task.mutable_tracking_delay()->set_enabled(false);
  const uint64_t fingerprint = gw::config::TaskFingerprint(trained_task);
  const double period_s = 1.0 / trained_task.control_frequency_hz();
  const gw::sim::ActionLimits limits{trained_task.max_rotation_speed_rad_s(),
                                     trained_task.max_translation_speed_mm_s()};
  // A policy file is read before anything waits, so a wrong one fails at once.
  const gw::learner::EpisodeDims dims = gw::learner::TaskEpisodeDims(trained_task);
  std::unique_ptr<gw::actor::ActionSource> policy;
  if (cli.Get("policy") != "live") policy = LoadPolicyFile(cli.Get("policy"), dims, limits);
  // The bench's registration: the C-arm the tracker back-projects with (the same imaging block).
  const gw::sim::CArm carm(gw::sim::CArmFromConfig(config.sim().imaging(), vessel));

  std::vector<gw::actor::EvaluationTarget> targets;
  if (cli.IsSet("targets")) {
    targets = gw::actor::ReadTargetsCsv(cli.Get("targets"), vessel);
  } else {
    targets = gw::actor::DrawEvaluationTargets(
        vessel,
        cli.IsSet("targets-per-branch")
            ? static_cast<int>(cli.GetInt("targets-per-branch", 1, 100000))
            : 10,
        static_cast<uint64_t>(cli.GetInt("seed", 0, INT64_MAX)));
  }

  const fs::path run_dir = cli.IsSet("run-dir") ? fs::path(cli.Get("run-dir"))
                                                : fs::path("runs") / ("testbench-" + TimeStamp());
  const fs::path eval_dir = run_dir / "eval", video_dir = run_dir / "videos";
  fs::create_directories(eval_dir);
  if (videos != "none") fs::create_directories(video_dir);
  gw::actor::WriteTargetsCsv(targets, vessel, eval_dir / "targets.csv");

  gw::dds::Participant participant(gw::dds::ParticipantOptionsFor(config.dds(), "testbench"));
  gw::actor::DdsBenchIo io(&participant, videos == "none" ? 0 : 24);
  std::optional<gw::dds::Writer<gw::rl::v2::EpisodeChunk>> chunks;
  if (stream) {
    chunks.emplace(
        participant.MakeWriterOnTopic<gw::rl::v2::EpisodeChunk>(gw::dds::kBenchEpisodeChunkTopic));
  }
  spdlog::info("testbench on domain {} ({}): {} targets, run dir {}", participant.domain_id(),
               participant.profile(), targets.size(), run_dir.string());

  // The bench: a tracker publishing, a manipulator listening and homed.
  const std::string domain = std::to_string(participant.domain_id());
  if (!WaitUntil([&] { return io.tracker_writers() > 0; }, wait_s))
    throw std::runtime_error("no gw-tracker on domain " + domain + " within --wait-s");
  if (!WaitUntil([&] { return io.manipulator_readers() > 0 && io.State().has_value(); }, wait_s))
    throw std::runtime_error("no gw-manipulator on domain " + domain + " within --wait-s");
  if (!io.State()->homed) {
    spdlog::info("homing the manipulator");
    io.SendHome();
    if (!WaitUntil([&] { return io.State()->homed; }, wait_s))
      throw std::runtime_error("the manipulator did not home within --wait-s: " + io.State()->mode);
  }

  gw::actor::BenchSettings settings;
  settings.control_period_s = period_s;
  settings.limits = limits;
  // The twin and a real bench alike hold the wire this far in with the carriage at home.
  settings.wire_at_home_mm = config.sim().initial_inserted_length_mm();
  settings.start_inserted_mm = config.sim().initial_inserted_length_mm();
  settings.return_to_start = !confirm;
  std::atomic<bool> stop{false};
  settings.stop = &stop;
  gw::actor::BenchWireEnvironment bench(vessel, carm, &io, settings);
  gw::actor::NavigationTask task(bench_task, &bench, 1);

  if (!(task.dims() == dims)) throw std::logic_error("the bench task's dimensions differ");

  // The live policy (a file policy was loaded above, before anything waited).
  std::unique_ptr<gw::actor::LivePolicy> live;
  if (!policy) {
    live = std::make_unique<gw::actor::LivePolicy>(&participant, fingerprint, dims);
    spdlog::info("waiting for the learner's policy (task {})",
                 gw::config::TaskFingerprintText(fingerprint));
    if (!live->WaitForFirst(std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000))))
      throw std::runtime_error("no usable PolicyWeights on domain " + domain + " within --wait-s");
    policy = live->Newest();
  }
  spdlog::info("policy: {}", policy->description());

  std::thread stop_watch([&] {
    while (!gw::deploy::ShutdownSignal::WaitFor(std::chrono::milliseconds(100)) && !stop) {
    }
    stop = true;
  });
  struct StopWatch {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~StopWatch() {
      stop = true;
      thread.join();
    }
  } stop_watch_guard{stop, stop_watch};

  gw::actor::EpisodeVideo video(&io, carm, vessel, trained_task.control_frequency_hz(),
                                trained_task.success_radius_mm());
  std::ofstream steps_csv(eval_dir / "steps.csv");
  steps_csv << gw::actor::BenchStepCsvHeader() << "\n";
  std::vector<gw::actor::BenchEpisodeRow> rows;
  std::vector<gw::actor::BenchStepRecord> all_steps;
  uint64_t next_chunk_seq = 0;
  int bench_episode_id = 0;
  constexpr int kAttemptsPerTarget = 3;
  const std::vector<int> mains = gw::actor::MainBranches(vessel);

  for (size_t k = 0; k < targets.size() && !stop; ++k) {
    const gw::actor::EvaluationTarget& target = targets[k];
    for (int attempt = 1; attempt <= kAttemptsPerTarget && !stop; ++attempt) {
      // The bench must execute the policy's commands before an episode starts: after an
      // operator took over, an e-stop or a fault, this waits for it to be given back.
      // A device that lost its homing (an e-stop, a re-armed fault) and stands idle with
      // nobody else in control is homed again; the policy's HOME re-arms nothing (operators do).
      auto last_home = Clock::now() - std::chrono::seconds(10);
      if (!WaitUntil(
              [&] {
                const auto s = io.State();
                const auto& raw = io.raw_state();
                if (s && !s->homed && raw && raw->mode() == gw::tb::v2::MANIPULATOR_IDLE &&
                    !raw->estop_latched() && !raw->operator_in_control() &&
                    Clock::now() - last_home > std::chrono::seconds(5)) {
                  spdlog::info("homing the manipulator again");
                  io.SendHome();
                  last_home = Clock::now();
                }
                return s && s->moving_allowed;
              },
              wait_s)) {
        if (stop) break;
        throw std::runtime_error("the manipulator does not execute the policy's commands (" +
                                 (io.State() ? io.State()->mode : std::string("no state")) +
                                 ") for --wait-s");
      }
      if (live && live->Poll()) {
        policy = live->Newest();
        spdlog::info("switched to {}", policy->description());
      }
      if (confirm) {
        std::cout << "episode " << rows.size() << ": put the wire at the start and confirm (Enter)"
                  << std::endl;
        if (!WaitForConfirmation()) {
          stop = true;
          break;
        }
      }
      const int index = static_cast<int>(rows.size());
      char name[64];
      std::snprintf(name, sizeof name, "episode_%03d.avi", index);
      const std::string title = "episode " + std::to_string(index) + " -> " +
                                vessel.branches()[target.target_branch].name;
      if (videos != "none") video.Begin(video_dir / name, target.point_mm, title);
      gw::actor::BenchEpisodeResult result =
          gw::actor::RunBenchEpisode(&task, &bench, policy.get(), target, index, &stop,
                                     [&](const gw::actor::BenchStepRecord& r) {
                                       if (videos != "none") video.Add(r);
                                       steps_csv << gw::actor::BenchStepCsvRow(r) << "\n";
                                     });
      steps_csv.flush();
      const bool finished = result.error.empty();
      const std::string verdict =
          finished ? gw::learner::OutcomeName(result.trajectory.outcome) : result.error;
      const bool success =
          finished && result.trajectory.outcome == gw::learner::EpisodeOutcome::kSuccess;
      // With --videos failures a success's video is removed once written: the recorder does
      // not know the verdict before the end.
      if (videos != "none") video.End(verdict, success, /*keep=*/videos == "all" || !success);
      spdlog::info("episode {} ({}/{} targets, {}): {} after {} steps, {}", index, k + 1,
                   targets.size(), vessel.branches()[mains[target.main_branch]].name, verdict,
                   result.trajectory.steps, result.policy);
      if (finished && chunks && result.trajectory.steps > 0) {
        result.episode.evaluation = false;  // experience for the learner
        for (const auto& chunk :
             gw::learner::SplitEpisode(result.episode, dims, fingerprint, /*actor_id=*/0,
                                       static_cast<uint64_t>(bench_episode_id++), &next_chunk_seq,
                                       config.max_chunk_bytes())) {
          chunks->Write(chunk);
        }
      }
      all_steps.insert(all_steps.end(), result.steps.begin(), result.steps.end());
      const bool stopped = result.stopped;
      rows.push_back({std::move(result), std::nullopt, std::nullopt});
      if (finished || stopped) break;
      spdlog::warn("episode {} ended by the bench (attempt {}/{} at this target): {}", index,
                   attempt, kAttemptsPerTarget, verdict);
    }
  }
  bench.Stop();
  // The encoder may still be behind (a loaded machine): the files and counts below are final
  // only once it has written out its queue.
  video.Finish();

  // The report: the bench's own files first, so that nothing the twin's records hold (a
  // truncated row, a missing file) can cost them.
  const gw::actor::EvaluationReport report = gw::actor::BenchReport(rows, vessel);
  gw::actor::WriteReportCsv(report, eval_dir / "evaluation.csv");
  gw::actor::WriteBenchEpisodesCsv(rows, vessel, eval_dir / "episodes.csv");
  gw::actor::DrawReportTrajectories(report, vessel, eval_dir / "trajectories.png");
  std::vector<double> to_command_s;
  for (const auto& r : all_steps)
    if (r.command_sent_s > 0) to_command_s.push_back(r.command_sent_s - r.frame_stamp_s);
  if (!to_command_s.empty()) {
    spdlog::info("frame acquired -> command sent ({} commands): p50 {:.1f} ms, p99 {:.1f} ms",
                 to_command_s.size(), 1e3 * gw::deploy::Quantile(to_command_s, 0.5),
                 1e3 * gw::deploy::Quantile(to_command_s, 0.99));
  }
  if (cli.IsSet("twin-run-dir")) {
    const fs::path twin = cli.Get("twin-run-dir");
    try {
      const auto truth = gw::actor::ReadTwinTruth(twin / "twin_truth.csv");
      gw::actor::JudgeAgainstTruth(truth, vessel, trained_task.success_radius_mm(), &rows);
      gw::actor::WriteBenchEpisodesCsv(rows, vessel, eval_dir / "episodes.csv");  // + truth
      const gw::actor::LoopLatencies latency = gw::actor::DeviceLatencies(
          all_steps, gw::actor::ReadTwinDevice(twin / "twin_device.csv"), truth);
      auto summary = [](const char* from, const char* to, const std::vector<double>& s) {
        if (s.empty()) return;
        spdlog::info(
            "loop latency, {} -> {} ({} commands): p50 {:.1f} ms, p99 {:.1f} ms, max "
            "{:.1f} ms",
            from, to, s.size(), 1e3 * gw::deploy::Quantile(s, 0.5),
            1e3 * gw::deploy::Quantile(s, 0.99), 1e3 * gw::deploy::Quantile(s, 1.0));
      };
      summary("frame acquired", "velocity frame on the device", latency.acquired_to_device_s);
      summary("frame published", "velocity frame on the device", latency.published_to_device_s);
      // The agent's acceleration ramp included: when the device runs at the commanded speed.
      summary("frame acquired", "the commanded speed on the device",
              latency.acquired_to_setpoint_s);
    } catch (const std::exception& e) {
      spdlog::error("the twin's records could not be read, the report has no truth: {}", e.what());
    }
  }
  int aborted = 0;
  for (const auto& row : rows) aborted += !row.result.error.empty();
  std::ostringstream text;
  text << gw::actor::FormatReportTable(report) << "\n"
       << gw::actor::FormatTargetSiteTable(report, vessel);
  if (aborted > 0)
    text << aborted << " episode(s) ended by the bench (eval/episodes.csv says why)\n";
  if (const std::string truth = gw::actor::FormatTruthTable(rows); !truth.empty())
    text << "\n" << truth;
  std::cout << text.str();
  std::ofstream(eval_dir / "report.txt") << text.str();
  spdlog::info(
      "wrote {} ({} episodes, {} video frames, {} left out; {} tracked frames skipped "
      "as stale)",
      eval_dir.string(), rows.size(), video.frames_written(), video.frames_missing(),
      io.frames_skipped());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-testbench",
                              "The testbench actor: a trained policy drives a bench (real or "
                              "the digital twin) through the tracker and the manipulator.");
  gw::deploy::AddProcessFlags(cli, "actor_worker");
  cli.AddFlag("policy", "live|FILE",
              "live: the learner on the domain; FILE: a checkpoint, a run dir, or policy.onnx");
  cli.AddFlag("targets", "FILE", "targets, one 'branch,x_mm,y_mm,z_mm' per line");
  cli.AddFlag("targets-per-branch", "N",
              "targets per main branch, drawn as gw-eval draws them (default 10)");
  cli.AddFlag("seed", "S", "seed of the drawn targets (gw-eval's default: the same targets)",
              "2022");
  cli.AddFlag("run-dir", "DIR", "where the report and videos go (default runs/testbench-TIME)");
  cli.AddSwitch("confirm", "between episodes, wait for the operator (a line on stdin)");
  cli.AddFlag("videos", "all|failures|none", "a video per episode", "all");
  cli.AddFlag("twin-run-dir", "DIR", "gw-twin's run dir: its truth and device log in the report");
  cli.AddSwitch("stream-to-learner", "send finished episodes to the learner as bench experience");
  cli.AddFlag("wait-s", "S", "how long to wait for the bench, the policy, or control back", "60");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-testbench", -1, cli.Get("log-level"));
    gw::deploy::ShutdownSignal::Install();
    return Run(cli);
  });
}
