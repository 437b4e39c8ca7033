#include "learner/run/run_directory.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "deploy/runtime/atomic_file.h"
#include "learner/learning/onnx_export.h"
#include "learner/run/learning_curve.h"

namespace gw::learner {
namespace {

// A process killed while it wrote a checkpoint leaves its temporary file (.ckpt-*.tmp-*); with
// a large replay that is hundreds of MB a restart would otherwise never get back.
void RemoveStaleTemporaryFiles(const std::filesystem::path& folder) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".ckpt-", 0) == 0 && name.find(".tmp-") != std::string::npos) {
      spdlog::info("removing {}, left by a checkpoint write that did not finish", name);
      std::filesystem::remove(entry.path(), ec);
    }
  }
}

}  // namespace

std::string Format(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int length = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(length > 0 ? static_cast<size_t>(length) : 0, '\0');
  if (length > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

// A CSV file opened for appending; the header is written when the file is new. Each row goes
// out in one write(2), so a killed process loses at most the row it was writing. A row the
// disk has no room for (ENOSPC, EDQUOT, EIO) is cut off again, so the file never holds half a
// row that the next one would run into; the failure is logged once until rows fit again.
class RunDirectory::CsvFile {
 public:
  CsvFile(const std::filesystem::path& path, const std::string& header) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw std::runtime_error("cannot open " + path.string() +
                               " for writing: " + std::strerror(errno));
    }
    struct stat st {};
    if (::fstat(fd_, &st) == 0 && st.st_size == 0) Row(header);
  }
  ~CsvFile() { ::close(fd_); }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  void Row(const std::string& row) {
    const std::string line = row + "\n";
    struct stat st {};
    const off_t size_before = ::fstat(fd_, &st) == 0 ? st.st_size : -1;
    ssize_t n;
    do {
      n = ::write(fd_, line.data(), line.size());
    } while (n < 0 && errno == EINTR);
    if (n == static_cast<ssize_t>(line.size())) {
      if (failing_) spdlog::info("{}: rows are written again", path_.string());
      failing_ = false;
      return;
    }
    const int error = n < 0 ? errno : ENOSPC;  // a short write: the disk filled up
    if (n > 0 && size_before >= 0 && ::ftruncate(fd_, size_before) != 0) {
      spdlog::error("{}: cannot cut off a half-written row", path_.string());
    }
    if (!failing_) {
      spdlog::warn("{}: a row could not be written ({}); rows are dropped until there is room",
                   path_.string(), std::strerror(error));
    }
    failing_ = true;
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool failing_ = false;
};

RunDirectory::RunDirectory(std::filesystem::path dir, bool resume,
                           const std::string& effective_config_text)
    : dir_(std::move(dir)), resume_(resume) {
  std::filesystem::create_directories(dir_ / "checkpoints");
  RemoveStaleTemporaryFiles(dir_ / "checkpoints");
  const auto config_path = dir_ / "config.pbtxt";
  if (!resume || !std::filesystem::exists(config_path)) {
    gw::deploy::WriteFileAtomically(config_path, effective_config_text);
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
      "wall_s,kind,episode,outcome,steps,target,policy_version,rotation_sign_changes,actor,"
      "actor_episode");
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
    FinishCheckpoint();  // a failure has been logged by the write itself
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
  NewestCheckpoint newest = ReadNewestGoodCheckpoint(dir_);
  for (const std::string& refusal : newest.refusals) {
    spdlog::error("checkpoint refused: {}", refusal);
  }
  if (!newest.refusals.empty()) {
    spdlog::warn("resuming from an earlier checkpoint, {}: the {} newer one(s) could not be read",
                 newest.file.filename().string(), newest.refusals.size());
  }
  spdlog::info("resuming from {}", newest.file.string());
  return std::move(newest.checkpoint);
}

void RunDirectory::RecordEpisode(const EpisodeRow& r) {
  std::lock_guard<std::mutex> lock(mutex_);
  episodes_csv_->Row(Format(
      "%.1f,%s,%lld,%s,%d,%s,%lld,%d,%lld,%lld", r.wall_s, r.evaluation ? "evaluation" : "training",
      static_cast<long long>(r.index), OutcomeName(r.outcome), r.steps, r.target.c_str(),
      static_cast<long long>(r.policy_version), r.rotation_sign_changes,
      static_cast<long long>(r.source_actor), static_cast<long long>(r.source_episode)));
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

// What a checkpoint holds, as its log line says once the file is on disk.
struct CheckpointContents {
  int64_t replay_transitions = 0, updates = 0, policy_version = 0;
};

CheckpointContents ContentsOf(const Learner& learner) {
  return {static_cast<int64_t>(learner.replay_transitions()),
          static_cast<int64_t>(learner.counters().updates),
          static_cast<int64_t>(learner.counters().policy_version)};
}

std::string NewestGoodCheckpointName(const std::filesystem::path& run_dir) {
  const auto all = ListCheckpoints(run_dir);
  return all.empty() ? std::string("none yet") : all.front().filename().string();
}

// Serialises, writes atomically, prunes and logs; runs on either thread. A write that fails
// (a full disk, an I/O error) leaves no partial file and prunes nothing, so every checkpoint
// written before it is still there; it is logged as a warning and returned as an error.
// The success line is written after the file is complete (renamed into place), also for a
// background write: whoever reads the log may rely on the checkpoint it names being there.
CheckpointWrite StoreCheckpoint(const checkpoint::Checkpoint& c,
                                const std::filesystem::path& run_dir,
                                const CheckpointContents& contents, int keep_last,
                                double capture_s) {
  const auto t0 = SteadyClock::now();
  CheckpointWrite result{CheckpointPath(run_dir, contents.updates), ""};
  try {
    WriteCheckpointFile(c, result.file);
  } catch (const std::exception& e) {
    result.error = e.what();
    spdlog::warn("checkpoint {} not written: {}; the newest good checkpoint is {}",
                 result.file.filename().string(), result.error, NewestGoodCheckpointName(run_dir));
    return result;
  }
  try {
    PruneCheckpoints(run_dir, keep_last);
  } catch (const std::exception& e) {
    spdlog::warn("older checkpoints not pruned: {}", e.what());
  }
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(result.file, ec);
  spdlog::info(
      "checkpoint {} holds replay {} transitions, {} updates, policy version {} ({:.1f} MB; "
      "captured in {:.2f} s, written in {:.2f} s)",
      result.file.filename().string(), contents.replay_transitions, contents.updates,
      contents.policy_version, ec ? 0.0 : bytes / 1e6, capture_s, SecondsSince(t0));
  return result;
}

}  // namespace

std::filesystem::path RunDirectory::WriteCheckpoint(Learner& learner,
                                                    const checkpoint::Progress& progress,
                                                    bool include_replay, int keep_last) {
  std::lock_guard lock(checkpoint_mutex_);
  FinishCheckpointLocked();
  const auto t0 = SteadyClock::now();
  const auto c = CaptureCheckpoint(learner, progress, include_replay);
  const CheckpointWrite w =
      StoreCheckpoint(c, dir_, ContentsOf(learner), keep_last, SecondsSince(t0));
  if (!w.ok()) {
    ++failed_checkpoints_;
    throw CheckpointError("checkpoint " + w.file.string() + " not written: " + w.error +
                          "; the newest good checkpoint is " + NewestGoodCheckpointName(dir_));
  }
  return w.file;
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

std::optional<CheckpointWrite> RunDirectory::FinishCheckpoint() {
  std::lock_guard lock(checkpoint_mutex_);
  return FinishCheckpointLocked();
}

std::optional<CheckpointWrite> RunDirectory::FinishCheckpointLocked() {
  if (!pending_checkpoint_.valid()) return std::nullopt;
  CheckpointWrite w = pending_checkpoint_.get();
  if (!w.ok()) ++failed_checkpoints_;
  return w;
}

void RunDirectory::ExportPolicy(const PolicySnapshot& policy) const {
  ExportPolicyOnnx(policy, dir_ / "policy.onnx",
                   "gwnav actor, policy version " + std::to_string(policy.version));
}

}  // namespace gw::learner
