#include "learner/run/training_run.h"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace gw::learner {
namespace {

double Seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// The success rate over the last kSuccessWindow training episodes goes into every metrics row.
constexpr size_t kSuccessWindow = 100;

}  // namespace

TrainingRun::TrainingRun(const TrainingRunOptions& o)
    : config_(o.config),
      dims_(o.dims),
      learner_(o.config, o.dims, o.action_low, o.action_high),
      run_(o.run_dir, o.resume, o.effective_config_text),
      schedule_(o.config.evaluation().every_training_episodes(),
                static_cast<int>(o.config.evaluation().episodes())) {
  progress_.next_evaluation_at_episode = schedule_.next_at_episode();
}

bool TrainingRun::Restore() {
  const auto c = run_.ReadNewestCheckpoint();
  if (!c) return false;
  RestoreCheckpoint(*c, &learner_);
  progress_ = RunProgress::FromCheckpoint(c->progress());
  schedule_.Restore(progress_.evaluation_rounds, progress_.next_evaluation_at_episode);
  last_steps_ = progress_.training_env_steps;
  last_updates_ = learner_.counters().updates;
  spdlog::info(
      "resumed at {} updates, policy version {}, {} training episodes, {} env steps, replay {} "
      "transitions",
      learner_.counters().updates, learner_.counters().policy_version, progress_.training_episodes,
      progress_.training_env_steps, learner_.replay_transitions());
  return true;
}

double TrainingRun::WallS() const {
  return progress_.wall_offset_s + Seconds(Clock::now() - start_);
}

void TrainingRun::RecordTrainingEpisode(const Episode& e, int rotation_sign_changes) {
  ++progress_.training_episodes;
  progress_.training_env_steps += e.transitions();
  recent_training_success_.push_back(e.outcome == EpisodeOutcome::kSuccess);
  if (recent_training_success_.size() > kSuccessWindow) recent_training_success_.pop_front();
  run_.RecordEpisode({WallS(), false, progress_.training_episodes, e.outcome, e.transitions(),
                      e.target_label, e.policy_version, rotation_sign_changes, e.source_actor,
                      e.source_episode});
}

const EvaluationRound* TrainingRun::MaybeOpenRound(int64_t due_count) {
  const EvaluationRound* opened =
      schedule_.MaybeOpen(due_count, progress_.training_episodes, progress_.training_env_steps);
  if (opened) {
    progress_.evaluation_rounds = schedule_.rounds_started();
    progress_.next_evaluation_at_episode = schedule_.next_at_episode();
  }
  return opened;
}

std::optional<EvaluationRound> TrainingRun::RecordEvaluationEpisode(
    int64_t round, EpisodeOutcome outcome, int steps, const std::string& target,
    int64_t policy_version, int rotation_sign_changes) {
  const double wall_s = WallS();
  ++progress_.evaluation_episodes;
  progress_.evaluation_env_steps += steps;
  run_.RecordEpisode({wall_s, true, progress_.evaluation_episodes, outcome, steps, target,
                      policy_version, rotation_sign_changes});
  if (!schedule_.is_open() || schedule_.open_round().round != round) return std::nullopt;
  std::optional<EvaluationRound> done = schedule_.Record(outcome);
  if (!done) return std::nullopt;
  done->updates = learner_.counters().updates;
  done->wall_s = wall_s;
  run_.RecordRound(*done);
  run_.RedrawCurve();
  latest_success_rate_ = done->success_rate;
  progress_.best_success_rate = std::max(progress_.best_success_rate, done->success_rate);
  if (done->success_rate >= 0.9 && progress_.first_success_90_wall_s < 0) {
    progress_.first_success_90_wall_s = wall_s;
    progress_.first_success_90_env_steps = done->training_env_steps;
  }
  rounds_.push_back(*done);
  return done;
}

bool TrainingRun::Update(std::chrono::milliseconds timeout) {
  const auto stats = learner_.Update(timeout);
  if (!stats) return false;
  loss_critic_ += stats->critic_loss;
  loss_actor_ += stats->actor_loss;
  q_mean_ += stats->q_mean;
  ++loss_count_;
  return true;
}

double TrainingRun::mean_critic_loss() const {
  return loss_critic_ / std::max<int64_t>(loss_count_, 1);
}
double TrainingRun::mean_actor_loss() const {
  return loss_actor_ / std::max<int64_t>(loss_count_, 1);
}
double TrainingRun::mean_q() const { return q_mean_ / std::max<int64_t>(loss_count_, 1); }

MetricsRow TrainingRun::PeriodMetrics(double period_s) {
  const LearnerCounters c = learner_.counters();
  MetricsRow m;
  m.wall_s = WallS();
  m.training_env_steps = progress_.training_env_steps;
  m.evaluation_env_steps = progress_.evaluation_env_steps;
  m.training_episodes = progress_.training_episodes;
  m.updates = c.updates;
  m.replay_transitions = learner_.replay_transitions();
  m.env_steps_per_s = env_steps_per_s_ = (progress_.training_env_steps - last_steps_) / period_s;
  m.updates_per_s = updates_per_s_ = (c.updates - last_updates_) / period_s;
  m.critic_loss = mean_critic_loss();
  m.actor_loss = mean_actor_loss();
  m.q_mean = mean_q();
  for (bool s : recent_training_success_) m.train_success_rate_100 += s;
  if (!recent_training_success_.empty()) {
    m.train_success_rate_100 /= recent_training_success_.size();
  }
  m.eval_success_rate = latest_success_rate_;
  m.policy_version = c.policy_version;
  m.rejected_episodes = c.rejected_episodes;
  return m;
}

void TrainingRun::RecordMetrics(const MetricsRow& row) {
  run_.RecordMetrics(row);
  run_.RedrawCurve();
  last_steps_ = row.training_env_steps;
  last_updates_ = row.updates;
  loss_critic_ = loss_actor_ = q_mean_ = 0;
  loss_count_ = 0;
}

checkpoint::Progress TrainingRun::ProgressState() const {
  return progress_.ToCheckpoint(schedule_.is_open(), WallS());
}

bool TrainingRun::CheckpointDue() const {
  return Seconds(Clock::now() - last_checkpoint_) >= config_.checkpoint().every_s();
}

std::filesystem::path TrainingRun::Checkpoint(bool final, const checkpoint::Progress& state) {
  const auto& c = config_.checkpoint();
  std::filesystem::path file;
  if (final) {
    file = last_checkpoint_file_ =
        run_.WriteCheckpoint(learner_, state, c.include_replay(), c.keep_last());
  } else {  // training goes on while the file is written
    run_.BeginCheckpoint(learner_, state, c.include_replay(), c.keep_last());
  }
  last_checkpoint_ = Clock::now();  // its log line comes once the file is on disk
  return file;
}

bool TrainingRun::StopReached(const StopConditions& stop, double invocation_s) const {
  if (latest_success_rate_ >= stop.stop_at_success_rate) {
    spdlog::info("success rate {:.1f} % reached the stop level", 100 * latest_success_rate_);
    return true;
  }
  if (progress_.training_env_steps >= stop.max_env_steps) {
    spdlog::info("{} training env steps reached the limit of {}", progress_.training_env_steps,
                 stop.max_env_steps);
    return true;
  }
  if (invocation_s >= stop.max_wall_s) {
    spdlog::info("{:.0f} s reached the wall-time limit", invocation_s);
    return true;
  }
  if (stop.stop_requested && stop.stop_requested()) {
    spdlog::info("stop requested: writing a final checkpoint");
    return true;
  }
  return false;
}

TrainingResult TrainingRun::Finish(MetricsRow last_row) {
  RecordMetrics(last_row);
  Checkpoint(/*final=*/true, ProgressState());
  run_.ExportPolicy(*learner_.CurrentPolicy());
  TrainingResult r;
  r.rounds = rounds_;
  r.training_env_steps = progress_.training_env_steps;
  r.updates = learner_.counters().updates;
  r.wall_s = WallS();
  r.first_success_90_wall_s = progress_.first_success_90_wall_s;
  r.first_success_90_env_steps = progress_.first_success_90_env_steps;
  r.last_checkpoint = last_checkpoint_file_;
  return r;
}

}  // namespace gw::learner
