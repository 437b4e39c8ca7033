#include "actor_worker/local_trainer.h"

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

#include "learner/checkpoint.h"
#include "learner/learning_curve.h"
#include "learner/onnx_export.h"
#include "sim_core/simulator.h"

namespace gw::actor {
namespace {

using Clock = std::chrono::steady_clock;
using gw::learner::Episode;
using gw::learner::EpisodeOutcome;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// A CSV file opened for appending; the header is written when the file is new.
class CsvFile {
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

std::string Format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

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
  void Checkpoint();
  void Progress(double wall_s, double period_s);
  void RedrawCurve();
  gw::learner::checkpoint::Progress ProgressState(double wall_s);
  double WallS() const { return wall_offset_s_ + Seconds(Clock::now() - start_); }

  LocalTrainerOptions o_;
  gw::learner::EpisodeDims dims_;
  gw::learner::Learner learner_;
  std::atomic<bool> stop_{false};
  Clock::time_point start_ = Clock::now();
  double wall_offset_s_ = 0;

  std::mutex mutex_;  // everything below
  std::condition_variable inbox_changed_;
  std::deque<Episode> inbox_;
  int64_t training_started_ = 0, training_episodes_ = 0, evaluation_episodes_ = 0;
  int64_t training_env_steps_ = 0, evaluation_env_steps_ = 0, failed_episodes_ = 0;
  int64_t next_evaluation_at_ = 0, evaluation_rounds_ = 0, round_to_hand_ = 0, round_done_ = 0;
  int64_t open_round_ = -1;
  EvaluationRound round_;
  std::deque<bool> recent_training_success_;
  double best_success_rate_ = 0;
  LocalTrainingResult result_;
  std::vector<std::pair<double, double>> curve_, train_curve_;  // (env steps, success)
  std::unique_ptr<CsvFile> episodes_csv_, evaluations_csv_, metrics_csv_;
  // Loss accumulators of the learner thread (not shared).
  double loss_critic_ = 0, loss_actor_ = 0, q_mean_ = 0;
  int64_t loss_count_ = 0;
  int64_t last_steps_ = 0, last_updates_ = 0;
};

void Trainer::Prepare() {
  std::filesystem::create_directories(o_.run_dir / "checkpoints");
  const auto config_path = o_.run_dir / "config.pbtxt";
  if (!o_.resume || !std::filesystem::exists(config_path)) {
    std::ofstream(config_path) << o_.effective_config_text;
  }
  next_evaluation_at_ = o_.learner.evaluation().every_training_episodes();
  if (o_.resume) {
    const auto checkpoints = gw::learner::ListCheckpoints(o_.run_dir);
    if (checkpoints.empty()) {
      throw std::runtime_error("--resume: " + o_.run_dir.string() + " holds no checkpoint");
    }
    const auto c = gw::learner::ReadCheckpointFile(checkpoints.front());
    gw::learner::RestoreCheckpoint(c, &learner_);
    const auto& p = c.progress();
    training_episodes_ = training_started_ = p.training_episodes();
    evaluation_episodes_ = p.evaluation_episodes();
    training_env_steps_ = p.training_env_steps();
    evaluation_env_steps_ = p.evaluation_env_steps();
    evaluation_rounds_ = p.evaluation_rounds();
    wall_offset_s_ = p.wall_s();
    best_success_rate_ = p.best_success_rate();
    next_evaluation_at_ = std::max<int64_t>(p.next_evaluation_at_episode(), training_started_);
    result_.first_success_90_wall_s = p.first_success_90_wall_s();
    result_.first_success_90_env_steps = p.first_success_90_env_steps();
    // Rounds of earlier invocations, for the curve.
    std::ifstream in(o_.run_dir / "evaluations.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::stringstream row(line);
      std::string cell;
      std::vector<std::string> cells;
      while (std::getline(row, cell, ',')) cells.push_back(cell);
      if (cells.size() >= 6) curve_.emplace_back(std::stod(cells[1]), std::stod(cells[5]));
    }
    spdlog::info("resumed {} at {} updates, {} training episodes, {} env steps",
                 checkpoints.front().string(), learner_.counters().updates, training_episodes_,
                 training_env_steps_);
  } else if (!gw::learner::ListCheckpoints(o_.run_dir).empty()) {
    throw std::runtime_error(o_.run_dir.string() +
                             " already holds checkpoints: pass --resume or choose a new run dir");
  }
  episodes_csv_ = std::make_unique<CsvFile>(
      o_.run_dir / "episodes.csv",
      "wall_s,kind,episode,outcome,steps,target,policy_version,rotation_sign_changes");
  evaluations_csv_ = std::make_unique<CsvFile>(
      o_.run_dir / "evaluations.csv",
      "round,training_env_steps,training_episodes,updates,wall_s,success_rate,success,"
      "wrong_branch,entanglement,timeout");
  metrics_csv_ = std::make_unique<CsvFile>(
      o_.run_dir / "metrics.csv",
      "wall_s,training_env_steps,evaluation_env_steps,training_episodes,updates,replay_transitions,"
      "env_steps_per_s,updates_per_s,critic_loss,actor_loss,q_mean,train_success_rate_100,"
      "eval_success_rate,policy_version,rejected_episodes,failed_episodes");
}

Job Trainer::NextJob() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (round_to_hand_ > 0) {
    --round_to_hand_;
    return {true, open_round_};
  }
  if (open_round_ < 0 && training_started_ >= next_evaluation_at_) {
    open_round_ = ++evaluation_rounds_;
    round_ = EvaluationRound{};
    round_.round = open_round_;
    round_.training_env_steps = training_env_steps_;
    round_.training_episodes = training_episodes_;
    round_done_ = 0;
    round_to_hand_ = o_.learner.evaluation().episodes() - 1;
    next_evaluation_at_ = training_started_ + o_.learner.evaluation().every_training_episodes();
    return {true, open_round_};
  }
  ++training_started_;
  return {false, 0};
}

void Trainer::RecordEpisode(const Job& job, const Episode& e, const EpisodeSummary& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double wall = WallS();
  const int64_t index = job.evaluation ? ++evaluation_episodes_ : ++training_episodes_;
  episodes_csv_->Row(Format(
      "%.1f,%s,%lld,%s,%d,%s,%lld,%d", wall, job.evaluation ? "evaluation" : "training",
      static_cast<long long>(index), gw::learner::OutcomeName(s.outcome), s.steps,
      e.target_label.c_str(), static_cast<long long>(e.policy_version), s.rotation_sign_changes));
  if (!job.evaluation) {
    training_env_steps_ += s.steps;
    recent_training_success_.push_back(s.success);
    if (recent_training_success_.size() > 100) recent_training_success_.pop_front();
    return;
  }
  evaluation_env_steps_ += s.steps;
  if (job.round != open_round_) return;  // a round abandoned by a stop
  ++round_.outcomes[static_cast<int>(s.outcome)];
  if (++round_done_ < o_.learner.evaluation().episodes()) return;
  round_.success_rate = static_cast<double>(round_.outcomes[0]) / round_done_;
  round_.updates = learner_.counters().updates;
  round_.wall_s = wall;
  evaluations_csv_->Row(
      Format("%lld,%lld,%lld,%lld,%.1f,%.4f,%d,%d,%d,%d", static_cast<long long>(round_.round),
             static_cast<long long>(round_.training_env_steps),
             static_cast<long long>(round_.training_episodes),
             static_cast<long long>(round_.updates), round_.wall_s, round_.success_rate,
             round_.outcomes[0], round_.outcomes[1], round_.outcomes[2], round_.outcomes[3]));
  spdlog::info(
      "evaluation round {}: success {:.1f} % ({} episodes; wrong branch {}, "
      "entanglement {}, timeout {}) at {} env steps, {:.0f} s",
      round_.round, 100 * round_.success_rate, round_done_, round_.outcomes[1], round_.outcomes[2],
      round_.outcomes[3], round_.training_env_steps, wall);
  best_success_rate_ = std::max(best_success_rate_, round_.success_rate);
  if (round_.success_rate >= 0.9 && result_.first_success_90_wall_s < 0) {
    result_.first_success_90_wall_s = wall;
    result_.first_success_90_env_steps = round_.training_env_steps;
  }
  curve_.emplace_back(static_cast<double>(round_.training_env_steps), round_.success_rate);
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
    } catch (const gw::sim::SimulationError& e) {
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
  gw::learner::checkpoint::Progress p;
  std::lock_guard<std::mutex> lock(mutex_);
  p.set_training_episodes(training_episodes_);
  p.set_evaluation_episodes(evaluation_episodes_);
  p.set_training_env_steps(training_env_steps_);
  p.set_evaluation_env_steps(evaluation_env_steps_);
  // An open round is redone after a resume.
  p.set_evaluation_rounds(open_round_ >= 0 ? evaluation_rounds_ - 1 : evaluation_rounds_);
  p.set_next_evaluation_at_episode(open_round_ >= 0 ? training_episodes_ : next_evaluation_at_);
  p.set_wall_s(wall_s);
  p.set_best_success_rate(best_success_rate_);
  p.set_first_success_90_wall_s(result_.first_success_90_wall_s);
  p.set_first_success_90_env_steps(result_.first_success_90_env_steps);
  return p;
}

void Trainer::Checkpoint() {
  const auto t0 = Clock::now();
  const auto c = gw::learner::CaptureCheckpoint(learner_, ProgressState(WallS()),
                                                o_.learner.checkpoint().include_replay());
  const auto path = gw::learner::CheckpointPath(o_.run_dir, learner_.counters().updates);
  gw::learner::WriteCheckpointFile(c, path);
  gw::learner::PruneCheckpoints(o_.run_dir, o_.learner.checkpoint().keep_last());
  result_.last_checkpoint = path;
  spdlog::info("checkpoint {} ({:.1f} MB, {:.2f} s)", path.filename().string(),
               std::filesystem::file_size(path) / 1e6, Seconds(Clock::now() - t0));
}

void Trainer::RedrawCurve() {
  std::vector<std::pair<double, double>> curve, train;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    curve = curve_;
    train = train_curve_;
  }
  gw::learner::CurveSeries eval{"evaluation success (150 noise-free episodes)", {}, {}, 0x1f77b4};
  for (const auto& [x, y] : curve) {
    eval.x.push_back(x);
    eval.y.push_back(y);
  }
  gw::learner::CurveSeries training{
      "training success (last 100 episodes, with noise)", {}, {}, 0xff7f0e};
  for (const auto& [x, y] : train) {
    training.x.push_back(x);
    training.y.push_back(y);
  }
  gw::learner::PlotAxes axes{"gwnav: success rate over exploration steps",
                             "training env steps",
                             "success rate",
                             0.0,
                             1.0,
                             0.9};
  try {
    gw::learner::DrawLearningCurve({eval, training}, axes, o_.run_dir / "learning_curve.png");
  } catch (const std::exception& e) {
    spdlog::warn("{}", e.what());
  }
}

void Trainer::Progress(double wall_s, double period_s) {
  const gw::learner::LearnerCounters c = learner_.counters();
  int64_t steps, eval_steps, episodes, failed;
  double train_success = 0, eval_success = -1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    steps = training_env_steps_;
    eval_steps = evaluation_env_steps_;
    episodes = training_episodes_;
    failed = failed_episodes_;
    for (bool s : recent_training_success_) train_success += s;
    if (!recent_training_success_.empty()) train_success /= recent_training_success_.size();
    if (!curve_.empty()) eval_success = curve_.back().second;
    train_curve_.emplace_back(static_cast<double>(steps), train_success);
  }
  const double steps_per_s = (steps - last_steps_) / period_s;
  const double updates_per_s = (c.updates - last_updates_) / period_s;
  last_steps_ = steps;
  last_updates_ = c.updates;
  const double n = std::max<int64_t>(loss_count_, 1);
  metrics_csv_->Row(
      Format("%.1f,%lld,%lld,%lld,%lld,%lld,%.1f,%.1f,%.5f,%.5f,%.4f,%.3f,%.4f,%lld,%lld,%lld",
             wall_s, static_cast<long long>(steps), static_cast<long long>(eval_steps),
             static_cast<long long>(episodes), static_cast<long long>(c.updates),
             static_cast<long long>(learner_.replay_transitions()), steps_per_s, updates_per_s,
             loss_critic_ / n, loss_actor_ / n, q_mean_ / n, train_success, eval_success,
             static_cast<long long>(c.policy_version), static_cast<long long>(c.rejected_episodes),
             static_cast<long long>(failed)));
  spdlog::info(
      "{:.0f} s | env steps {} ({:.0f}/s) | updates {} ({:.1f}/s) | replay {} | "
      "train success {:.0f} % | eval {} | Q {:.2f} | critic loss {:.4f}",
      wall_s, steps, steps_per_s, c.updates, updates_per_s, learner_.replay_transitions(),
      100 * train_success,
      eval_success < 0 ? std::string("-") : Format("%.1f %%", 100 * eval_success), q_mean_ / n,
      loss_critic_ / n);
  loss_critic_ = loss_actor_ = q_mean_ = 0;
  loss_count_ = 0;
}

LocalTrainingResult Trainer::Run() {
  Prepare();
  {
    const auto c = learner_.counters();
    last_steps_ = training_env_steps_;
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
      RedrawCurve();
    }
    if (Seconds(now - last_checkpoint) >= o_.learner.checkpoint().every_s()) {
      Checkpoint();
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
      if (training_env_steps_ >= o_.max_env_steps) done = true;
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
  RedrawCurve();
  Checkpoint();
  const auto snapshot = learner_.CurrentPolicy();
  gw::learner::ExportPolicyOnnx(*snapshot, o_.run_dir / "policy.onnx",
                                "gwnav actor, policy version " + std::to_string(snapshot->version));
  result_.training_env_steps = training_env_steps_;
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
