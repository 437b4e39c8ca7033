#include "actor_worker/local/local_trainer.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "actor_worker/task/wire_environment.h"
#include "learner/learning/checkpoint.h"
#include "learner/learning/run_progress.h"

namespace gw::actor {
namespace {

using Clock = std::chrono::steady_clock;
using gw::learner::Episode;
using gw::learner::EpisodeOutcome;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct Job {
  bool evaluation = false;
  int64_t round = 0;
};

class Trainer {
 public:
  explicit Trainer(const LocalTrainerOptions& o)
      : o_(o),
        dims_(o.make_environment(-1)->dims()),
        learner_(o.learner, dims_, o.action_low, o.action_high) {}

  LocalTrainingResult Run();

 private:
  void Prepare();
  void EnvironmentLoop(int index);
  Job NextJob();
  void RecordEpisode(const Job& job, const Episode& e, const EpisodeSummary& s);
  void Checkpoint(bool final);
  void Progress(double wall_s, double period_s);
  gw::learner::checkpoint::Progress ProgressState(double wall_s);
  double WallS() const { return progress_.wall_offset_s + Seconds(Clock::now() - start_); }

  LocalTrainerOptions o_;
  gw::learner::EpisodeDims dims_;
  gw::learner::Learner learner_;
  std::atomic<bool> stop_{false};
  Clock::time_point start_ = Clock::now();

  std::mutex mutex_;  // everything below
  std::condition_variable inbox_changed_;
  std::deque<Episode> inbox_;
  gw::learner::RunProgress progress_;
  int64_t training_started_ = 0, failed_episodes_ = 0, round_to_hand_ = 0, round_done_ = 0;
  int64_t open_round_ = -1;
  EvaluationRound round_;
  std::deque<bool> recent_training_success_;
  double latest_success_rate_ = -1;
  LocalTrainingResult result_;
  std::unique_ptr<gw::learner::RunDirectory> run_;
  // Loss accumulators of the learner thread (not shared).
  double loss_critic_ = 0, loss_actor_ = 0, q_mean_ = 0;
  int64_t loss_count_ = 0;
  int64_t last_steps_ = 0, last_updates_ = 0;
};

void Trainer::Prepare() {
  run_ =
      std::make_unique<gw::learner::RunDirectory>(o_.run_dir, o_.resume, o_.effective_config_text);
  progress_.next_evaluation_at_episode = o_.learner.evaluation().every_training_episodes();
  if (const auto c = run_->ReadNewestCheckpoint()) {
    gw::learner::RestoreCheckpoint(*c, &learner_);
    progress_ = gw::learner::RunProgress::FromCheckpoint(c->progress());
    training_started_ = progress_.training_episodes;
    spdlog::info("resumed at {} updates, {} training episodes, {} env steps",
                 learner_.counters().updates, progress_.training_episodes,
                 progress_.training_env_steps);
  }
}

Job Trainer::NextJob() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (round_to_hand_ > 0) {
    --round_to_hand_;
    return {true, open_round_};
  }
  if (open_round_ < 0 && training_started_ >= progress_.next_evaluation_at_episode) {
    open_round_ = ++progress_.evaluation_rounds;
    round_ = EvaluationRound{};
    round_.round = open_round_;
    round_.training_env_steps = progress_.training_env_steps;
    round_.training_episodes = progress_.training_episodes;
    round_done_ = 0;
    round_to_hand_ = o_.learner.evaluation().episodes() - 1;
    progress_.next_evaluation_at_episode =
        training_started_ + o_.learner.evaluation().every_training_episodes();
    return {true, open_round_};
  }
  ++training_started_;
  return {false, 0};
}

void Trainer::RecordEpisode(const Job& job, const Episode& e, const EpisodeSummary& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double wall = WallS();
  const int64_t index =
      job.evaluation ? ++progress_.evaluation_episodes : ++progress_.training_episodes;
  run_->RecordEpisode(wall, job.evaluation, index, s.outcome, s.steps, e.target_label,
                      e.policy_version, s.rotation_sign_changes);
  if (!job.evaluation) {
    progress_.training_env_steps += s.steps;
    recent_training_success_.push_back(s.success);
    if (recent_training_success_.size() > 100) recent_training_success_.pop_front();
    return;
  }
  progress_.evaluation_env_steps += s.steps;
  if (job.round != open_round_) return;  // a round abandoned by a stop
  ++round_.outcomes[static_cast<int>(s.outcome)];
  if (++round_done_ < o_.learner.evaluation().episodes()) return;
  round_.success_rate = static_cast<double>(round_.outcomes[0]) / round_done_;
  round_.updates = learner_.counters().updates;
  round_.wall_s = wall;
  run_->RecordRound(round_);
  latest_success_rate_ = round_.success_rate;
  progress_.best_success_rate = std::max(progress_.best_success_rate, round_.success_rate);
  if (round_.success_rate >= 0.9 && progress_.first_success_90_wall_s < 0) {
    progress_.first_success_90_wall_s = wall;
    progress_.first_success_90_env_steps = round_.training_env_steps;
  }
  result_.rounds.push_back(round_);
  open_round_ = -1;
  inbox_changed_.notify_all();
}

void Trainer::EnvironmentLoop(int index) {
  std::unique_ptr<GoalEnvironment> env;
  try {
    env = o_.make_environment(index);
  } catch (const std::exception& e) {
    spdlog::error("environment {} cannot be built: {}", index, e.what());
    stop_ = true;
    return;
  }
  uint64_t started = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    started = static_cast<uint64_t>(training_started_);  // a resumed run draws new episodes
  }
  std::mt19937_64 rng(o_.seed * 1000003ull + static_cast<uint64_t>(index) * 7919ull + started);
  std::unique_ptr<gw::learner::Policy> policy;
  while (!stop_) {
    const Job job = NextJob();
    const auto snapshot = learner_.CurrentPolicy();
    if (!policy || policy->version() != snapshot->version) {
      policy = std::make_unique<gw::learner::Policy>(*snapshot);
    }
    EpisodeSummary summary;
    Episode episode;
    try {
      episode = RunEpisode(env.get(), policy.get(), o_.exploration, job.evaluation, &rng, &summary);
    } catch (const EnvironmentError& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++failed_episodes_;
      spdlog::warn("environment {}: episode discarded: {}", index, e.what());
      if (job.evaluation && job.round == open_round_) ++round_to_hand_;  // replace it
      continue;
    }
    if (!job.evaluation) {
      while (!stop_ &&
             !learner_.AdmitInsert(episode.transitions(), std::chrono::milliseconds(200))) {
      }
      if (stop_) break;
    }
    RecordEpisode(job, episode, summary);
    if (!job.evaluation) {
      std::lock_guard<std::mutex> lock(mutex_);
      inbox_.push_back(std::move(episode));
      inbox_changed_.notify_all();
    }
  }
}

gw::learner::checkpoint::Progress Trainer::ProgressState(double wall_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  return progress_.ToCheckpoint(open_round_ >= 0, wall_s);
}

void Trainer::Checkpoint(bool final) {
  const auto& config = o_.learner.checkpoint();
  if (final) {
    result_.last_checkpoint = run_->WriteCheckpoint(learner_, ProgressState(WallS()),
                                                    config.include_replay(), config.keep_last());
  } else {  // training goes on while the file is written
    run_->BeginCheckpoint(learner_, ProgressState(WallS()), config.include_replay(),
                          config.keep_last());
  }
}

void Trainer::Progress(double wall_s, double period_s) {
  const gw::learner::LearnerCounters c = learner_.counters();
  gw::learner::MetricsRow m;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    m.training_env_steps = progress_.training_env_steps;
    m.evaluation_env_steps = progress_.evaluation_env_steps;
    m.training_episodes = progress_.training_episodes;
    m.failed_episodes = failed_episodes_;
    for (bool s : recent_training_success_) m.train_success_rate_100 += s;
    if (!recent_training_success_.empty()) {
      m.train_success_rate_100 /= recent_training_success_.size();
    }
    m.eval_success_rate = latest_success_rate_;
  }
  m.wall_s = wall_s;
  m.env_steps_per_s = (m.training_env_steps - last_steps_) / period_s;
  m.updates_per_s = (c.updates - last_updates_) / period_s;
  last_steps_ = m.training_env_steps;
  last_updates_ = c.updates;
  const double n = std::max<int64_t>(loss_count_, 1);
  m.updates = c.updates;
  m.replay_transitions = learner_.replay_transitions();
  m.critic_loss = loss_critic_ / n;
  m.actor_loss = loss_actor_ / n;
  m.q_mean = q_mean_ / n;
  m.policy_version = c.policy_version;
  m.rejected_episodes = c.rejected_episodes;
  run_->RecordMetrics(m);
  loss_critic_ = loss_actor_ = q_mean_ = 0;
  loss_count_ = 0;
}

LocalTrainingResult Trainer::Run() {
  Prepare();
  {
    const auto c = learner_.counters();
    last_steps_ = progress_.training_env_steps;
    last_updates_ = c.updates;
  }
  spdlog::info("training in {} with {} environment threads (observation {}, goal {}, action {})",
               o_.run_dir.string(), o_.environments, dims_.observation, dims_.goal_input,
               dims_.action);
  std::vector<std::thread> threads;
  for (int i = 0; i < o_.environments; ++i) threads.emplace_back([this, i] { EnvironmentLoop(i); });

  auto last_progress = Clock::now(), last_checkpoint = Clock::now();
  size_t rounds_drawn = 0;
  const auto invocation_start = Clock::now();
  while (!stop_) {
    std::deque<Episode> arrived;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      arrived.swap(inbox_);
    }
    for (const Episode& e : arrived) {
      const std::string error = learner_.Ingest(e);
      if (!error.empty()) spdlog::warn("episode rejected: {}", error);
    }
    if (const auto stats = learner_.Update(std::chrono::milliseconds(10))) {
      loss_critic_ += stats->critic_loss;
      loss_actor_ += stats->actor_loss;
      q_mean_ += stats->q_mean;
      ++loss_count_;
    }
    const auto now = Clock::now();
    if (Seconds(now - last_progress) >= o_.progress_period_s) {
      Progress(WallS(), Seconds(now - last_progress));
      last_progress = now;
      run_->RedrawCurve();
    }
    if (Seconds(now - last_checkpoint) >= o_.learner.checkpoint().every_s()) {
      Checkpoint(/*final=*/false);
      last_checkpoint = Clock::now();
    }
    bool done = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (result_.rounds.size() != rounds_drawn) {
        rounds_drawn = result_.rounds.size();
        if (result_.rounds.back().success_rate >= o_.stop_at_success_rate) {
          spdlog::info("success rate {:.1f} % reached the stop level",
                       100 * result_.rounds.back().success_rate);
          done = true;
        }
      }
      if (progress_.training_env_steps >= o_.max_env_steps) done = true;
    }
    if (Seconds(now - invocation_start) >= o_.max_wall_s) done = true;
    if (o_.stop_requested && o_.stop_requested()) {
      spdlog::info("stop requested: writing a final checkpoint");
      done = true;
    }
    if (done) stop_ = true;
  }
  learner_.Cancel();
  inbox_changed_.notify_all();
  for (std::thread& t : threads) t.join();
  // Episodes already handed over are data: keep them.
  for (const Episode& e : inbox_) learner_.Ingest(e);
  inbox_.clear();
  Progress(WallS(), std::max(1e-3, Seconds(Clock::now() - last_progress)));
  run_->RedrawCurve();
  Checkpoint(/*final=*/true);
  run_->ExportPolicy(*learner_.CurrentPolicy());
  result_.training_env_steps = progress_.training_env_steps;
  result_.first_success_90_wall_s = progress_.first_success_90_wall_s;
  result_.first_success_90_env_steps = progress_.first_success_90_env_steps;
  result_.updates = learner_.counters().updates;
  result_.wall_s = WallS();
  return result_;
}

}  // namespace

LocalTrainingResult TrainLocally(const LocalTrainerOptions& options) {
  if (options.environments < 1) throw std::invalid_argument("need at least one environment");
  if (!options.make_environment) throw std::invalid_argument("no environment factory");
  Trainer trainer(options);
  return trainer.Run();
}

}  // namespace gw::actor
