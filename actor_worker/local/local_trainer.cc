#include "actor_worker/local/local_trainer.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <thread>

#include "actor_worker/task/wire_environment.h"
#include "learner/run/training_run.h"

namespace gw::actor {
namespace {

using Clock = std::chrono::steady_clock;
using gw::learner::Episode;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct Job {
  bool evaluation = false;
  int64_t round = 0;
};

gw::learner::TrainingRunOptions RunOptionsFor(const LocalTrainerOptions& o) {
  gw::learner::TrainingRunOptions r;
  r.config = o.learner;
  r.dims = o.make_environment(-1)->dims();
  r.action_low = o.action_low;
  r.action_high = o.action_high;
  r.run_dir = o.run_dir;
  r.resume = o.resume;
  r.effective_config_text = o.effective_config_text;
  return r;
}

class Trainer {
 public:
  explicit Trainer(const LocalTrainerOptions& o) : o_(o), run_(RunOptionsFor(o)) {}

  LocalTrainingResult Run();

 private:
  void EnvironmentLoop(int index);
  Job NextJob();
  void RecordEpisode(const Job& job, const Episode& e, const EpisodeSummary& s);
  gw::learner::MetricsRow PeriodMetrics(double period_s);

  LocalTrainerOptions o_;
  gw::learner::TrainingRun run_;
  std::atomic<bool> stop_{false};

  std::mutex mutex_;  // everything below, and run_'s bookkeeping (training_run.h)
  std::deque<Episode> inbox_;
  // Training episodes handed out (the evaluation schedule counts these: an environment asks
  // for its next episode before the one it ran has been taken in), evaluation episodes of the
  // open round still to hand out, and the episodes the environments could not finish.
  int64_t training_started_ = 0, round_to_hand_ = 0, failed_episodes_ = 0;
};

Job Trainer::NextJob() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (round_to_hand_ > 0) {
    --round_to_hand_;
    return {true, run_.schedule().open_round().round};
  }
  if (const gw::learner::EvaluationRound* opened = run_.MaybeOpenRound(training_started_)) {
    round_to_hand_ = run_.schedule().episodes_per_round() - 1;
    return {true, opened->round};
  }
  ++training_started_;
  return {false, 0};
}

void Trainer::RecordEpisode(const Job& job, const Episode& e, const EpisodeSummary& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!job.evaluation) {
    run_.RecordTrainingEpisode(e, s.rotation_sign_changes);
    return;
  }
  run_.RecordEvaluationEpisode(job.round, s.outcome, s.steps, e.target_label, e.policy_version,
                               s.rotation_sign_changes);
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
  gw::learner::Learner& learner = run_.learner();
  while (!stop_) {
    const Job job = NextJob();
    const auto snapshot = learner.CurrentPolicy();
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
      const bool round_still_open =
          run_.schedule().is_open() && run_.schedule().open_round().round == job.round;
      if (job.evaluation && round_still_open) ++round_to_hand_;  // replace it
      continue;
    }
    if (!job.evaluation) {
      while (!stop_ &&
             !learner.AdmitInsert(episode.transitions(), std::chrono::milliseconds(200))) {
      }
      if (stop_) break;
    }
    RecordEpisode(job, episode, summary);
    if (!job.evaluation) {
      std::lock_guard<std::mutex> lock(mutex_);
      inbox_.push_back(std::move(episode));
    }
  }
}

gw::learner::MetricsRow Trainer::PeriodMetrics(double period_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  gw::learner::MetricsRow m = run_.PeriodMetrics(period_s);
  m.failed_episodes = failed_episodes_;
  return m;
}

LocalTrainingResult Trainer::Run() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (run_.Restore()) training_started_ = run_.progress().training_episodes;
  }
  const gw::learner::EpisodeDims& dims = run_.dims();
  spdlog::info("training in {} with {} environment threads (observation {}, goal {}, action {})",
               o_.run_dir.string(), o_.environments, dims.observation, dims.goal_input,
               dims.action);
  std::vector<std::thread> threads;
  for (int i = 0; i < o_.environments; ++i) threads.emplace_back([this, i] { EnvironmentLoop(i); });

  gw::learner::StopConditions stop;
  stop.max_wall_s = o_.max_wall_s;
  stop.max_env_steps = o_.max_env_steps;
  stop.stop_at_success_rate = o_.stop_at_success_rate;
  stop.stop_requested = o_.stop_requested;
  gw::learner::Learner& learner = run_.learner();
  auto last_progress = Clock::now();
  const auto invocation_start = Clock::now();
  while (!stop_) {
    std::deque<Episode> arrived;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      arrived.swap(inbox_);
    }
    for (const Episode& e : arrived) {
      const std::string error = learner.Ingest(e);
      if (!error.empty()) spdlog::warn("episode rejected: {}", error);
    }
    run_.Update(std::chrono::milliseconds(10));
    const auto now = Clock::now();
    if (Seconds(now - last_progress) >= o_.progress_period_s) {
      run_.RecordMetrics(PeriodMetrics(Seconds(now - last_progress)));
      last_progress = now;
    }
    if (run_.CheckpointDue()) {
      gw::learner::checkpoint::Progress state;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        state = run_.ProgressState();
      }
      run_.Checkpoint(/*final=*/false, state);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (run_.StopReached(stop, Seconds(now - invocation_start))) stop_ = true;
  }
  learner.Cancel();
  for (std::thread& t : threads) t.join();
  // Episodes already handed over are data: keep them.
  for (const Episode& e : inbox_) learner.Ingest(e);
  inbox_.clear();
  return run_.Finish(PeriodMetrics(std::max(1e-3, Seconds(Clock::now() - last_progress))));
}

}  // namespace

LocalTrainingResult TrainLocally(const LocalTrainerOptions& options) {
  if (options.environments < 1) throw std::invalid_argument("need at least one environment");
  if (!options.make_environment) throw std::invalid_argument("no environment factory");
  Trainer trainer(options);
  return trainer.Run();
}

}  // namespace gw::actor
