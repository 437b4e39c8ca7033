// RunDirectory: the files of one training run, written the same way by gw-train-local and by
// the learner process, so a run dir means one thing whichever trained it.
//
//   config.pbtxt        the effective configuration (kept as it was when a run is resumed)
//   metrics.csv         one row per progress period (MetricsRow), logged as a progress line too
//   evaluations.csv     one row per finished evaluation round
//   episodes.csv        one row per finished episode, training and evaluation; a training
//                       episode of an actor names it and the actor's episode id
//   learning_curve.png  evaluation success (and training success) over training env steps,
//                       redrawn on demand (like the paper's Fig. 4)
//   checkpoints/        ckpt-<updates>.gwck, the newest keep_last of them (written atomically,
//                       in the background while training goes on)
//   policy.onnx         the actor, exported when the run stops
//
// A new run refuses a folder that already holds checkpoints; a resumed one needs one. Resuming
// appends to the CSV files and reads the earlier rounds back for the curve.
// Thread-safety: every method may be called from any thread (one internal mutex).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "learner/learning/checkpoint.h"
#include "learner/learning/episode.h"
#include "learner/learning/policy.h"
#include "learner/run/evaluation_schedule.h"

namespace gw::learner {

struct MetricsRow {
  double wall_s = 0;
  int64_t training_env_steps = 0, evaluation_env_steps = 0, training_episodes = 0;
  int64_t updates = 0, replay_transitions = 0;
  double env_steps_per_s = 0, updates_per_s = 0;
  double critic_loss = 0, actor_loss = 0, q_mean = 0;
  double train_success_rate_100 = 0;  // last 100 training episodes, with noise
  double eval_success_rate = -1;      // latest round; < 0 before the first
  int64_t policy_version = 0, rejected_episodes = 0, failed_episodes = 0;
  std::string extra;  // appended to the progress line (e.g. "live actors 15")
};

// What became of one checkpoint write.
struct CheckpointWrite {
  std::filesystem::path file;  // the checkpoint (where it would have been, if it failed)
  std::string error;           // why it is not on disk; empty if it is, whole
  bool ok() const { return error.empty(); }
};

// One row of episodes.csv.
struct EpisodeRow {
  double wall_s = 0;
  bool evaluation = false;
  int64_t index = 0;  // the run's count of training (or evaluation) episodes
  EpisodeOutcome outcome = EpisodeOutcome::kTimeout;
  int steps = 0;
  std::string target;
  int64_t policy_version = 0;
  int rotation_sign_changes = -1;
  int64_t source_actor = -1, source_episode = -1;  // Episode::source_*
};

class RunDirectory {
 public:
  // Creates the folder and checkpoints/, writes config.pbtxt (unless resuming a run that has
  // one) and opens the CSV files. Throws std::runtime_error on an unusable folder.
  RunDirectory(std::filesystem::path dir, bool resume, const std::string& effective_config_text);
  ~RunDirectory();

  const std::filesystem::path& path() const { return dir_; }
  // The newest checkpoint of a resumed run that reads back whole: newer ones that are refused
  // (truncated, bit-flipped) are logged, renamed to *.refused and passed over. Throws
  // CheckpointError if the run has none that reads back; nullopt for a new run.
  std::optional<checkpoint::Checkpoint> ReadNewestCheckpoint() const;

  void RecordEpisode(const EpisodeRow& row);
  // evaluations.csv row, a log line, and a point of the curve.
  void RecordRound(const EvaluationRound& round);
  // metrics.csv row and the progress log line.
  void RecordMetrics(const MetricsRow& row);
  void RedrawCurve() const;

  // Captures, writes atomically and prunes; returns the file. Waits for a background write
  // first (so checkpoints land in order and the newest one is this). Throws CheckpointError,
  // naming the newest good checkpoint, if the file cannot be written (a full disk): the run's
  // earlier checkpoints are untouched.
  std::filesystem::path WriteCheckpoint(Learner& learner, const checkpoint::Progress& progress,
                                        bool include_replay, int keep_last);
  // The same, but only the capture (a consistent copy of the learner) runs on the caller's
  // thread; serialising, the fsync'ed write and pruning run on a background thread, so a
  // 200 MB replay does not stall training for seconds. At most one write is in flight: a new
  // one waits for the last. A background write that fails (a full disk) is a warning in the
  // log, not an error: training goes on, the earlier checkpoints are untouched, and the next
  // periodic checkpoint tries again.
  void BeginCheckpoint(Learner& learner, const checkpoint::Progress& progress, bool include_replay,
                       int keep_last);
  // Waits for the background write, if any, and says what became of it; nullopt if there was
  // none.
  std::optional<CheckpointWrite> FinishCheckpoint();
  // Checkpoint writes that failed since the folder was opened.
  int64_t failed_checkpoints() const { return failed_checkpoints_.load(); }
  void ExportPolicy(const PolicySnapshot& policy) const;

 private:
  class CsvFile;
  std::optional<CheckpointWrite> FinishCheckpointLocked();
  std::filesystem::path dir_;
  mutable std::mutex mutex_;
  std::unique_ptr<CsvFile> episodes_csv_, evaluations_csv_, metrics_csv_;
  std::vector<std::pair<double, double>> eval_curve_, train_curve_;  // (env steps, success)
  bool resume_ = false;
  std::mutex checkpoint_mutex_;                            // guards pending_checkpoint_
  std::future<CheckpointWrite> pending_checkpoint_;        // the background write
  std::atomic<int64_t> failed_checkpoints_{0};
};

// (training env steps, wall_s, success rate) of every round in a run dir's evaluations.csv.
// Throws std::runtime_error if the file cannot be read, and on a short row unless
// skip_short_rows (a resumed run tolerates the row a killed process left half written).
struct EvaluationPoint {
  double training_env_steps = 0, wall_s = 0, success_rate = 0;
};
std::vector<EvaluationPoint> ReadEvaluations(const std::filesystem::path& run_dir,
                                             bool skip_short_rows);

// printf into a std::string (CSV rows and log fields).
std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace gw::learner
