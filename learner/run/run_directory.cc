#include "learner/run/run_directory.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "learner/learning/onnx_export.h"
#include "learner/run/learning_curve.h"

namespace gw::learner {

std::string Format(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

// A CSV file opened for appending; the header is written when the file is new. Rows are
// flushed at once, so a killed process loses at most the row it was writing.
class RunDirectory::CsvFile {
 public:
  CsvFile(const std::filesystem::path& path, const std::string& header) {
    const bool fresh = !std::filesystem::exists(path) || std::filesystem::file_size(path) == 0;
    out_.open(path, std::ios::app);
    if (!out_) throw std::runtime_error("cannot open " + path.string() + " for writing");
    if (fresh) out_ << header << "\n";
    out_.flush();
  }
  void Row(const std::string& row) {
    out_ << row << "\n";
    out_.flush();
  }

 private:
  std::ofstream out_;
};

RunDirectory::RunDirectory(std::filesystem::path dir, bool resume,
                           const std::string& effective_config_text)
    : dir_(std::move(dir)), resume_(resume) {
  std::filesystem::create_directories(dir_ / "checkpoints");
  const auto config_path = dir_ / "config.pbtxt";
  if (!resume || !std::filesystem::exists(config_path)) {
    std::ofstream(config_path) << effective_config_text;
  }
  if (resume) {
    if (ListCheckpoints(dir_).empty()) {
      throw std::runtime_error("--resume: " + dir_.string() + " holds no checkpoint");
    }
    // Rounds of earlier invocations, for the curve.
    if (std::filesystem::exists(dir_ / "evaluations.csv")) {
      for (const EvaluationPoint& p : ReadEvaluations(dir_, true)) {
        eval_curve_.emplace_back(p.training_env_steps, p.success_rate);
      }
    }
  } else if (!ListCheckpoints(dir_).empty()) {
    throw std::runtime_error(dir_.string() +
                             " already holds checkpoints: pass --resume or choose a new run dir");
  }
  episodes_csv_ = std::make_unique<CsvFile>(
      dir_ / "episodes.csv",
      "wall_s,kind,episode,outcome,steps,target,policy_version,rotation_sign_changes");
  evaluations_csv_ = std::make_unique<CsvFile>(
      dir_ / "evaluations.csv",
      "round,training_env_steps,training_episodes,updates,wall_s,success_rate,success,"
      "wrong_branch,entanglement,timeout");
  metrics_csv_ = std::make_unique<CsvFile>(
      dir_ / "metrics.csv",
      "wall_s,training_env_steps,evaluation_env_steps,training_episodes,updates,replay_transitions,"
      "env_steps_per_s,updates_per_s,critic_loss,actor_loss,q_mean,train_success_rate_100,"
      "eval_success_rate,policy_version,rejected_episodes,failed_episodes");
}

RunDirectory::~RunDirectory() {
  try {
    FinishCheckpoint();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
}

std::vector<EvaluationPoint> ReadEvaluations(const std::filesystem::path& run_dir,
                                             bool skip_short_rows) {
  // round,training_env_steps,training_episodes,updates,wall_s,success_rate,...
  const auto path = run_dir / "evaluations.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + " cannot be read");
  std::vector<EvaluationPoint> points;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    if (cells.size() < 6) {
      if (skip_short_rows) continue;
      throw std::runtime_error(path.string() + ": a short row: " + line);
    }
    points.push_back({std::stod(cells[1]), std::stod(cells[4]), std::stod(cells[5])});
  }
  return points;
}

std::optional<checkpoint::Checkpoint> RunDirectory::ReadNewestCheckpoint() const {
  if (!resume_) return std::nullopt;
  const auto checkpoints = ListCheckpoints(dir_);
  if (checkpoints.empty()) {
    throw std::runtime_error("--resume: " + dir_.string() + " holds no checkpoint");
  }
  spdlog::info("resuming from {}", checkpoints.front().string());
  return ReadCheckpointFile(checkpoints.front());
}

void RunDirectory::RecordEpisode(double wall_s, bool evaluation, int64_t index,
                                 EpisodeOutcome outcome, int steps, const std::string& target,
                                 int64_t policy_version, int rotation_sign_changes) {
  std::lock_guard<std::mutex> lock(mutex_);
  episodes_csv_->Row(Format("%.1f,%s,%lld,%s,%d,%s,%lld,%d", wall_s,
                            evaluation ? "evaluation" : "training", static_cast<long long>(index),
                            OutcomeName(outcome), steps, target.c_str(),
                            static_cast<long long>(policy_version), rotation_sign_changes));
}

void RunDirectory::RecordRound(const EvaluationRound& r) {
  std::lock_guard<std::mutex> lock(mutex_);
  evaluations_csv_->Row(
      Format("%lld,%lld,%lld,%lld,%.1f,%.4f,%d,%d,%d,%d", static_cast<long long>(r.round),
             static_cast<long long>(r.training_env_steps),
             static_cast<long long>(r.training_episodes), static_cast<long long>(r.updates),
             r.wall_s, r.success_rate, r.outcomes[0], r.outcomes[1], r.outcomes[2], r.outcomes[3]));
  spdlog::info(
      "evaluation round {}: success {:.1f} % ({} episodes; wrong branch {}, "
      "entanglement {}, timeout {}) at {} env steps, {:.0f} s",
      r.round, 100 * r.success_rate, r.episodes(), r.outcomes[1], r.outcomes[2], r.outcomes[3],
      r.training_env_steps, r.wall_s);
  eval_curve_.emplace_back(static_cast<double>(r.training_env_steps), r.success_rate);
}

void RunDirectory::RecordMetrics(const MetricsRow& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  metrics_csv_->Row(Format(
      "%.1f,%lld,%lld,%lld,%lld,%lld,%.1f,%.1f,%.5f,%.5f,%.4f,%.3f,%.4f,%lld,%lld,%lld", m.wall_s,
      static_cast<long long>(m.training_env_steps), static_cast<long long>(m.evaluation_env_steps),
      static_cast<long long>(m.training_episodes), static_cast<long long>(m.updates),
      static_cast<long long>(m.replay_transitions), m.env_steps_per_s, m.updates_per_s,
      m.critic_loss, m.actor_loss, m.q_mean, m.train_success_rate_100, m.eval_success_rate,
      static_cast<long long>(m.policy_version), static_cast<long long>(m.rejected_episodes),
      static_cast<long long>(m.failed_episodes)));
  train_curve_.emplace_back(static_cast<double>(m.training_env_steps), m.train_success_rate_100);
  spdlog::info(
      "{:.0f} s | env steps {} ({:.0f}/s) | updates {} ({:.1f}/s) | replay {} | "
      "train success {:.0f} % | eval {} | Q {:.2f} | critic loss {:.4f}{}{}",
      m.wall_s, m.training_env_steps, m.env_steps_per_s, m.updates, m.updates_per_s,
      m.replay_transitions, 100 * m.train_success_rate_100,
      m.eval_success_rate < 0 ? std::string("-") : Format("%.1f %%", 100 * m.eval_success_rate),
      m.q_mean, m.critic_loss, m.extra.empty() ? "" : " | ", m.extra);
}

void RunDirectory::RedrawCurve() const {
  CurveSeries eval{"evaluation success (noise-free episodes)", {}, {}, 0x1f77b4};
  CurveSeries training{"training success (last 100 episodes, with noise)", {}, {}, 0xff7f0e};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [x, y] : eval_curve_) {
      eval.x.push_back(x);
      eval.y.push_back(y);
    }
    for (const auto& [x, y] : train_curve_) {
      training.x.push_back(x);
      training.y.push_back(y);
    }
  }
  const PlotAxes axes{"gwnav: success rate over exploration steps",
                      "training env steps",
                      "success rate",
                      0.0,
                      1.0,
                      0.9};
  try {
    DrawLearningCurve({eval, training}, axes, dir_ / "learning_curve.png");
  } catch (const std::exception& e) {
    spdlog::warn("{}", e.what());
  }
}

namespace {

using SteadyClock = std::chrono::steady_clock;

double SecondsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

// Serialises, writes atomically, prunes and logs; runs on either thread.
// What a checkpoint holds, as its log line says once the file is on disk.
struct CheckpointContents {
  int64_t replay_transitions = 0, updates = 0, policy_version = 0;
};

CheckpointContents ContentsOf(const Learner& learner) {
  return {static_cast<int64_t>(learner.replay_transitions()),
          static_cast<int64_t>(learner.counters().updates),
          static_cast<int64_t>(learner.counters().policy_version)};
}

// The line is written after the file is complete (renamed into place), also for a background
// write: whoever reads the log may rely on the checkpoint it names being there.
std::filesystem::path StoreCheckpoint(const checkpoint::Checkpoint& c,
                                      const std::filesystem::path& run_dir,
                                      const CheckpointContents& contents, int keep_last,
                                      double capture_s) {
  const auto t0 = SteadyClock::now();
  const auto path = CheckpointPath(run_dir, contents.updates);
  WriteCheckpointFile(c, path);
  PruneCheckpoints(run_dir, keep_last);
  spdlog::info(
      "checkpoint {} holds replay {} transitions, {} updates, policy version {} ({:.1f} MB; "
      "captured in {:.2f} s, written in {:.2f} s)",
      path.filename().string(), contents.replay_transitions, contents.updates,
      contents.policy_version, std::filesystem::file_size(path) / 1e6, capture_s, SecondsSince(t0));
  return path;
}

}  // namespace

std::filesystem::path RunDirectory::WriteCheckpoint(Learner& learner,
                                                    const checkpoint::Progress& progress,
                                                    bool include_replay, int keep_last) {
  std::lock_guard lock(checkpoint_mutex_);
  FinishCheckpointLocked();
  const auto t0 = SteadyClock::now();
  const auto c = CaptureCheckpoint(learner, progress, include_replay);
  return StoreCheckpoint(c, dir_, ContentsOf(learner), keep_last, SecondsSince(t0));
}

void RunDirectory::BeginCheckpoint(Learner& learner, const checkpoint::Progress& progress,
                                   bool include_replay, int keep_last) {
  std::lock_guard lock(checkpoint_mutex_);
  FinishCheckpointLocked();
  const auto t0 = SteadyClock::now();
  auto c = std::make_shared<const checkpoint::Checkpoint>(
      CaptureCheckpoint(learner, progress, include_replay));
  const double capture_s = SecondsSince(t0);
  pending_checkpoint_ = std::async(
      std::launch::async, [c, dir = dir_, contents = ContentsOf(learner), keep_last, capture_s] {
        return StoreCheckpoint(*c, dir, contents, keep_last, capture_s);
      });
}

std::filesystem::path RunDirectory::FinishCheckpoint() {
  std::lock_guard lock(checkpoint_mutex_);
  return FinishCheckpointLocked();
}

std::filesystem::path RunDirectory::FinishCheckpointLocked() {
  if (!pending_checkpoint_.valid()) return {};
  return pending_checkpoint_.get();  // rethrows the write's error
}

void RunDirectory::ExportPolicy(const PolicySnapshot& policy) const {
  ExportPolicyOnnx(policy, dir_ / "policy.onnx",
                   "gwnav actor, policy version " + std::to_string(policy.version));
}

}  // namespace gw::learner
