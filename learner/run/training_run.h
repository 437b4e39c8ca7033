// TrainingRun: what one training run is, whatever feeds it: the Learner, its run directory,
// the run's progress counters, the evaluation schedule, the metrics of each progress period,
// checkpoints, the stop conditions and the final export. The one-process trainer
// (actor_worker/local) feeds it from environment threads through an in-memory queue; the learner
// process (learner/node) from DDS. Each transport only moves episodes and evaluation outcomes
// to it and adds its own fields to a metrics row (live actors, refused chunks, ...).
//
// Thread-safety: the Learner is thread-safe as learner.h says (AdmitInsert, CurrentPolicy from
// any thread). The run's bookkeeping (Record*, MaybeOpenRound, PeriodMetrics, ProgressState,
// StopReached) is serialised by the caller: the one-process trainer holds its mutex, the
// learner process has one thread. The period's loss means belong to the thread that calls
// Update, which must also be the one that calls PeriodMetrics and RecordMetrics, so that an
// update (tens of ms) never holds the caller's lock.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "idl/config/learner.pb.h"
#include "learner/learning/learner.h"
#include "learner/learning/run_progress.h"
#include "learner/run/evaluation_schedule.h"
#include "learner/run/run_directory.h"

namespace gw::learner {

struct TrainingRunOptions {
  gw::config::LearnerConfig config;
  EpisodeDims dims;
  VectorF action_low, action_high;  // physical limits the exported policy scales to
  std::filesystem::path run_dir;
  bool resume = false;
  std::string effective_config_text;  // written to config.pbtxt
};

// When a run stops (any of them): wall time of this invocation, training env steps in total, an
// evaluation round at or above a success rate, or stop_requested() (Ctrl-C).
struct StopConditions {
  double max_wall_s = 1e18;
  int64_t max_env_steps = INT64_MAX;
  double stop_at_success_rate = 2.0;
  std::function<bool()> stop_requested;
};

struct TrainingResult {
  std::vector<EvaluationRound> rounds;  // finished in this invocation
  int64_t training_env_steps = 0;
  int64_t updates = 0;
  double wall_s = 0;  // over all invocations of the run
  double first_success_90_wall_s = -1;
  int64_t first_success_90_env_steps = -1;
  std::filesystem::path last_checkpoint;
};

class TrainingRun {
 public:
  // Opens (or, resuming, reopens) the run directory. Throws std::runtime_error on an unusable
  // folder.
  explicit TrainingRun(const TrainingRunOptions& options);

  // Resuming: restores the learner and the progress from the newest checkpoint and returns
  // true; a new run: false. Throws what RunDirectory::ReadNewestCheckpoint throws.
  bool Restore();

  Learner& learner() { return learner_; }
  const Learner& learner() const { return learner_; }
  const RunProgress& progress() const { return progress_; }
  const EvaluationSchedule& schedule() const { return schedule_; }
  const EpisodeDims& dims() const { return dims_; }
  // Wall time of the whole run: earlier invocations plus this one.
  double WallS() const;

  // A training episode the learner has taken in: counted, its outcome in the success window of
  // the last 100, a row of episodes.csv.
  void RecordTrainingEpisode(const Episode& episode, int rotation_sign_changes = -1);
  // Opens an evaluation round if one is due at `due_count` training episodes (see
  // EvaluationSchedule::MaybeOpen); returns it, else nullptr.
  const EvaluationRound* MaybeOpenRound(int64_t due_count);
  // An evaluation episode of round `round` ended: counted, a row of episodes.csv; if `round` is
  // the open one, its outcome goes into it, and when it was the round's last, the round is
  // recorded (evaluations.csv, the curve, the best and the first >= 90 %) and returned. An
  // episode of another round (one given up by a stop) is counted and nothing more.
  std::optional<EvaluationRound> RecordEvaluationEpisode(int64_t round, EpisodeOutcome outcome,
                                                         int steps, const std::string& target,
                                                         int64_t policy_version,
                                                         int rotation_sign_changes);

  // One learner update if the rate limiter allows one within `timeout`; its losses go into the
  // current period's means. False if there was none.
  bool Update(std::chrono::milliseconds timeout);

  // The metrics of the progress period that just ended (period_s long): rates, losses, success;
  // the caller adds its own fields, then RecordMetrics writes the row, redraws the learning
  // curve and starts a new period.
  MetricsRow PeriodMetrics(double period_s);
  void RecordMetrics(const MetricsRow& row);
  // The latest round's success rate (< 0 before the first) and the env-steps and updates rates
  // of the last period.
  double latest_success_rate() const { return latest_success_rate_; }
  double env_steps_per_s() const { return env_steps_per_s_; }
  double updates_per_s() const { return updates_per_s_; }
  // Mean losses and Q of the current period so far.
  double mean_critic_loss() const;
  double mean_actor_loss() const;
  double mean_q() const;

  // What a checkpoint stores now (a round still open is redone after a resume).
  checkpoint::Progress ProgressState() const;
  // A periodic checkpoint (written in the background while training goes on) or the final one
  // (in the foreground; returns its file). `state` is ProgressState(), taken by the caller
  // where it serialises.
  std::filesystem::path Checkpoint(bool final, const checkpoint::Progress& state);
  bool CheckpointDue() const;

  // Whether a stop condition holds, `invocation_s` into this invocation; logs which.
  bool StopReached(const StopConditions& stop, double invocation_s) const;

  // The end of the run: the last metrics row, the curve, the final checkpoint and policy.onnx.
  // `last_row` carries the transport's fields (from PeriodMetrics). Returns the result.
  TrainingResult Finish(MetricsRow last_row);

 private:
  using Clock = std::chrono::steady_clock;

  gw::config::LearnerConfig config_;
  EpisodeDims dims_;
  Learner learner_;
  RunDirectory run_;
  RunProgress progress_;
  EvaluationSchedule schedule_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_checkpoint_ = Clock::now();
  std::deque<bool> recent_training_success_;
  double latest_success_rate_ = -1;
  std::vector<EvaluationRound> rounds_;
  // The current progress period.
  double loss_critic_ = 0, loss_actor_ = 0, q_mean_ = 0;
  int64_t loss_count_ = 0, last_steps_ = 0, last_updates_ = 0;
  double env_steps_per_s_ = 0, updates_per_s_ = 0;
  std::filesystem::path last_checkpoint_file_;
};

}  // namespace gw::learner
