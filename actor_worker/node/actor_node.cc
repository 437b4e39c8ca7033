#include "actor_worker/node/actor_node.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <thread>
#include <utility>

#include "actor_worker/task/episode_runner.h"
#include "deploy/runtime/sample_stats.h"
#include "idl/config/config_loader.h"
#include "idl/config/task_fingerprint.h"
#include "idl/dds/participant.h"
#include "learner/wire/episode_chunks.h"
#include "learner/wire/policy_weights.h"

namespace gw::actor {
namespace {

using Clock = std::chrono::steady_clock;
namespace wire = gw::rl::v2;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string Hostname() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

struct EvaluationRequest {
  uint64_t round = 0;
  uint32_t episodes = 0;
};

class ActorNode {
 public:
  ActorNode(const ActorNodeOptions& o, std::unique_ptr<NavigationTask> task);
  ActorNodeResult Run();

 private:
  void ControlLoop();  // heartbeat, commands, weights: its own thread
  void Execute(const wire::ActorControl& c);
  void TakeWeights();
  void LogDelivery();
  void WriteStatus(wire::ActorState state);
  void TrainingEpisode();
  void EvaluationEpisode(const EvaluationRequest& request);
  void FlushBuffered();
  // Whether the learner's gw/rl/IngestGate lets a training episode start: the newest gate
  // sample, and open while no learner publishes one (an older learner, or none matched).
  bool IntakeOpen();
  bool Send(const gw::learner::Episode& e);
  std::unique_ptr<gw::learner::Policy> CurrentPolicy();

  ActorNodeOptions o_;
  std::unique_ptr<NavigationTask> task_;
  gw::learner::EpisodeDims dims_;
  gw::dds::Participant participant_;
  gw::dds::Reader<wire::PolicyWeights> weights_reader_;
  gw::dds::Reader<wire::ActorControl> control_reader_;
  gw::dds::Reader<wire::TrainingStats> stats_reader_;
  gw::dds::Reader<wire::IngestGate> gate_reader_;
  gw::dds::Writer<wire::EpisodeChunk> chunk_writer_;
  gw::dds::Writer<wire::ActorStatus> status_writer_;
  gw::dds::Writer<wire::EvalResult> eval_writer_;
  std::mt19937_64 rng_;
  const uint64_t task_fingerprint_;  // of o_.config.task(), in every chunk and status
  const std::string task_text_;      // o_.config.task() as text, in every status
  bool told_other_task_ = false;     // the refusal of another task's weights is logged once
  const Clock::time_point start_ = Clock::now();
  const std::string hostname_ = Hostname();

  std::atomic<bool> stop_{false}, paused_{false};
  std::atomic<float> noise_scale_{1.0f};
  std::atomic<int> state_{wire::ACTOR_STARTING};
  std::atomic<int64_t> env_steps_{0}, episodes_{0}, learner_version_{0};
  std::atomic<uint64_t> last_chunk_seq_{0};
  std::atomic<int64_t> weights_refused_{0};
  std::vector<double> delivery_ms_;  // control thread

  std::mutex mutex_;  // guards the three below
  std::shared_ptr<const gw::learner::PolicySnapshot> newest_;
  std::deque<EvaluationRequest> evaluations_;
  uint64_t last_command_seq_ = 0;

  std::unique_ptr<gw::learner::Policy> policy_;  // main thread
  std::deque<gw::learner::Episode> buffered_;
  uint64_t next_chunk_seq_ = 0;
  bool gate_open_ = true;       // the newest IngestGate sample (main thread)
  double intake_closed_s_ = 0;  // spent waiting for the gate (main thread)
  // Episode ids count up from the actor's start time in microseconds, so that (actor id,
  // episode id) names one episode over the whole run, across restarts of this actor: the
  // learner's episodes.csv can then show that no episode was inserted twice.
  uint64_t next_episode_id_ =
      static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count());
  uint32_t evaluation_index_ = 0;
  uint64_t evaluation_round_ = 0;
  ActorNodeResult result_;
  double steps_per_s_ = 0;
  std::atomic<float> published_steps_per_s_{0};
};

ActorNode::ActorNode(const ActorNodeOptions& o, std::unique_ptr<NavigationTask> task)
    : o_(o),
      task_(std::move(task)),
      dims_(task_->dims()),
      participant_(gw::dds::ParticipantOptionsFor(o.config.dds(), "actor",
                                                  "actor_worker:" + std::to_string(o.actor_id))),
      weights_reader_(participant_.MakeReader<wire::PolicyWeights>()),
      control_reader_(participant_.MakeReader<wire::ActorControl>()),
      stats_reader_(participant_.MakeReader<wire::TrainingStats>()),
      gate_reader_(participant_.MakeReader<wire::IngestGate>()),
      chunk_writer_(participant_.MakeWriter<wire::EpisodeChunk>()),
      status_writer_(participant_.MakeWriter<wire::ActorStatus>()),
      eval_writer_(participant_.MakeWriter<wire::EvalResult>()),
      rng_(ActorExplorationSeed(o.config.seed(), o.actor_id)),
      task_fingerprint_(gw::config::TaskFingerprint(o.config.task())),
      task_text_(gw::config::ConfigToText(o.config.task())) {}

void ActorNode::WriteStatus(wire::ActorState state) {
  wire::ActorStatus s;
  s.actor_id(o_.actor_id);
  s.hostname(hostname_);
  s.pid(static_cast<uint32_t>(getpid()));
  s.state(state);
  uint64_t version = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (newest_) version = static_cast<uint64_t>(newest_->version);
  }
  s.policy_version(version);
  s.versions_behind(static_cast<uint64_t>(
      std::max<int64_t>(0, learner_version_ - static_cast<int64_t>(version))));
  s.env_steps(static_cast<uint64_t>(env_steps_.load()));
  s.episodes(static_cast<uint64_t>(episodes_.load()));
  s.last_chunk_seq(last_chunk_seq_.load());
  s.env_steps_per_s(published_steps_per_s_.load());
  s.noise_scale(noise_scale_.load());
  s.uptime_s(Seconds(Clock::now() - start_));
  s.task_fingerprint(task_fingerprint_);
  s.task_config(task_text_);
  status_writer_.Write(s);
}

void ActorNode::TakeWeights() {
  // Keep-last 1: whatever is waiting is the newest the learner published.
  int64_t written_ns = 0;
  while (auto w = weights_reader_.TakeNext(&written_ns)) {
    // Delivery time: the learner's write (its source timestamp; one host, one clock) to here.
    const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
    delivery_ms_.push_back(1e-6 * static_cast<double>(now_ns - written_ns));
    if (w->task_fingerprint() != task_fingerprint_) {
      ++weights_refused_;
      if (std::exchange(told_other_task_, true)) continue;
      spdlog::error(
          "policy weights version {} refused: the learner runs another task (fingerprint {}, "
          "this actor's {}); its log names the fields that differ, and later versions are "
          "refused without a word",
          w->version(), gw::config::TaskFingerprintText(w->task_fingerprint()),
          gw::config::TaskFingerprintText(task_fingerprint_));
      continue;
    }
    gw::learner::PolicySnapshot snapshot;
    if (const std::string error = gw::learner::FromPolicyWeights(*w, &snapshot); !error.empty()) {
      ++weights_refused_;
      spdlog::warn("policy weights version {} refused: {}", w->version(), error);
      continue;
    }
    if (snapshot.observation_dim() != dims_.observation ||
        snapshot.goal_dim() != dims_.goal_input ||
        snapshot.actor_shape.output_dim != dims_.action) {
      ++weights_refused_;
      spdlog::warn("policy weights version {} refused: trained for another task's dimensions",
                   w->version());
      continue;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!newest_) spdlog::info("first policy weights: version {}", snapshot.version);
    newest_ = std::make_shared<const gw::learner::PolicySnapshot>(std::move(snapshot));
  }
  while (auto s = stats_reader_.TakeNext())
    learner_version_ = static_cast<int64_t>(s->policy_version());
  if (delivery_ms_.size() >= 50) LogDelivery();
}

void ActorNode::LogDelivery() {
  if (delivery_ms_.empty()) return;
  using gw::deploy::Quantile;
  spdlog::info(
      "policy weights delivery over {} versions: p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms",
      delivery_ms_.size(), Quantile(delivery_ms_, 0.5), Quantile(delivery_ms_, 0.99),
      Quantile(delivery_ms_, 1.0));
  delivery_ms_.clear();
}

void ActorNode::Execute(const wire::ActorControl& c) {
  switch (c.command()) {
    case wire::CONTROL_PAUSE:
      paused_ = true;
      spdlog::info("paused");
      break;
    case wire::CONTROL_RESUME:
      paused_ = false;
      spdlog::info("resumed");
      break;
    case wire::CONTROL_STOP:
      spdlog::info("stop commanded");
      stop_ = true;
      break;
    case wire::CONTROL_SET_NOISE:
      if (c.noise_scale() >= 0 && c.noise_scale() <= 10) {
        noise_scale_ = c.noise_scale();
        spdlog::info("noise scale {}", c.noise_scale());
      } else {
        spdlog::warn("noise scale {} refused: outside [0, 10]", c.noise_scale());
      }
      break;
    case wire::CONTROL_EVALUATE: {
      std::lock_guard<std::mutex> lock(mutex_);
      // A repeated request for the same round replaces what was still due of it.
      std::erase_if(evaluations_,
                    [&](const EvaluationRequest& r) { return r.round == c.eval_round(); });
      evaluations_.push_back({c.eval_round(), c.eval_episodes()});
      break;
    }
    default:
      spdlog::warn("unknown control command {}", static_cast<int>(c.command()));
  }
}

void ActorNode::ControlLoop() {
  const auto period = std::chrono::duration<double>(o_.config.status_period_s());
  auto next_status = Clock::now();
  while (!stop_) {
    if (o_.stop_requested && o_.stop_requested()) stop_ = true;  // ends a running episode too
    TakeWeights();
    while (auto c = control_reader_.TakeNext()) {
      if (c->actor_id() != o_.actor_id) continue;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (c->command_seq() == last_command_seq_) continue;  // a repeat of the one just run
        last_command_seq_ = c->command_seq();
      }
      Execute(*c);
    }
    if (Clock::now() >= next_status) {
      WriteStatus(static_cast<wire::ActorState>(state_.load()));
      next_status += std::chrono::duration_cast<Clock::duration>(period);
      if (next_status < Clock::now()) next_status = Clock::now();
    }
    control_reader_.WaitForData(std::chrono::milliseconds(20));
  }
}

std::unique_ptr<gw::learner::Policy> ActorNode::CurrentPolicy() {
  std::shared_ptr<const gw::learner::PolicySnapshot> newest;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    newest = newest_;
  }
  if (!newest) return nullptr;
  if (policy_ && policy_->version() == newest->version) return std::move(policy_);
  return std::make_unique<gw::learner::Policy>(*newest);
}

bool ActorNode::Send(const gw::learner::Episode& e) {
  const auto chunks =
      gw::learner::SplitEpisode(e, dims_, task_fingerprint_, o_.actor_id, next_episode_id_++,
                                &next_chunk_seq_, o_.config.max_chunk_bytes());
  for (const wire::EpisodeChunk& chunk : chunks) {
    // A reliable writer that cannot deliver (the learner's reader is full: a learner that
    // stopped taking) returns false after max_blocking_time without keeping the sample.
    while (!chunk_writer_.Write(chunk)) {
      if (stop_ || chunk_writer_.MatchedReaders() == 0) return false;
    }
    last_chunk_seq_ = chunk.chunk_seq();
  }
  return true;
}

void ActorNode::FlushBuffered() {
  while (!buffered_.empty() && !stop_ && chunk_writer_.MatchedReaders() > 0) {
    if (!Send(buffered_.front())) {
      ++result_.episodes_dropped_unsent;
      if (!stop_) spdlog::warn("episode dropped: the learner went away while it was being sent");
    } else {
      ++result_.training_episodes;
    }
    buffered_.pop_front();
  }
}

bool ActorNode::IntakeOpen() {
  while (auto g = gate_reader_.TakeNext()) gate_open_ = g->open();
  return gate_open_ || gate_reader_.MatchedWriters() == 0;
}

void ActorNode::TrainingEpisode() {
  policy_ = CurrentPolicy();
  Exploration exploration;
  exploration.noise_sigma = o_.config.exploration().noise_sigma_fraction();
  exploration.random_action_probability = o_.config.exploration().random_action_probability();
  exploration.noise_scale = noise_scale_;
  EpisodeSummary summary;
  const auto t0 = Clock::now();
  gw::learner::Episode e;
  try {
    e = RunEpisode(task_.get(), policy_.get(), exploration, false, &rng_, &summary, &stop_);
  } catch (const EnvironmentError& error) {
    ++result_.failed_episodes;
    spdlog::warn("episode discarded: {}", error.what());
    return;
  }
  if (summary.aborted) return;
  if (policy_ == nullptr) e.policy_version = 0;  // random actions, before any weights
  env_steps_ += summary.steps;
  result_.env_steps += summary.steps;
  ++episodes_;
  const double dt = std::max(1e-6, Seconds(Clock::now() - t0));
  steps_per_s_ =
      steps_per_s_ == 0 ? summary.steps / dt : 0.8 * steps_per_s_ + 0.2 * summary.steps / dt;
  published_steps_per_s_ = static_cast<float>(steps_per_s_);
  buffered_.push_back(std::move(e));
  while (static_cast<int>(buffered_.size()) > o_.config.max_buffered_episodes()) {
    buffered_.pop_front();
    ++result_.episodes_dropped_unsent;
  }
}

void ActorNode::EvaluationEpisode(const EvaluationRequest& request) {
  if (request.round != evaluation_round_) {
    evaluation_round_ = request.round;
    evaluation_index_ = 0;
  }
  EpisodeSummary summary;
  gw::learner::Episode e;
  try {
    e = RunEpisode(task_.get(), policy_.get(), Exploration{}, true, &rng_, &summary, &stop_);
  } catch (const EnvironmentError& error) {
    ++result_.failed_episodes;
    spdlog::warn("evaluation episode discarded: {}", error.what());
    return;  // still due: the request stays
  }
  if (summary.aborted) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (EvaluationRequest& r : evaluations_) {
      if (r.round == request.round && r.episodes > 0) --r.episodes;
    }
    std::erase_if(evaluations_, [](const EvaluationRequest& r) { return r.episodes == 0; });
  }
  const double time_s = summary.steps * task_->control_period_s();
  const auto& branches = task_->vessel().branches();
  const int tip_branch = task_->frame().tip_branch;
  wire::EvalResult r;
  r.actor_id(o_.actor_id);
  r.eval_round(request.round);
  r.policy_version(static_cast<uint64_t>(policy_->version()));
  r.episode_index(evaluation_index_++);
  r.target_branch(task_->goal_label());
  const Eigen::Vector3d& target = task_->target_mm();
  r.target_mm({static_cast<float>(target.x()), static_cast<float>(target.y()),
               static_cast<float>(target.z())});
  r.outcome(gw::learner::ToWireOutcome(summary.outcome));
  r.steps(static_cast<uint32_t>(summary.steps));
  r.time_s(static_cast<float>(time_s));
  r.final_distance_mm(static_cast<float>((task_->frame().tip_mm - target).norm()));
  r.tip_branch(tip_branch >= 0 && tip_branch < static_cast<int>(branches.size())
                   ? branches[tip_branch].name
                   : "");
  r.rotation_sign_changes_per_s(
      static_cast<float>(time_s > 0 ? summary.rotation_sign_changes / time_s : 0.0));
  eval_writer_.Write(r);
  env_steps_ += summary.steps;
  ++result_.evaluation_episodes;
}

ActorNodeResult ActorNode::Run() {
  spdlog::info("actor {} on DDS domain {} ({}): observation {}, goal {}, action {}", o_.actor_id,
               participant_.domain_id(), participant_.profile(), dims_.observation,
               dims_.goal_input, dims_.action);
  std::thread control([this] { ControlLoop(); });
  // After the control thread and Fast DDS's threads exist, which keep their own priority.
  if (o_.simulation_nice != 0 && setpriority(PRIO_PROCESS, 0, o_.simulation_nice) != 0) {
    spdlog::warn("cannot set the simulation thread's nice value to {}", o_.simulation_nice);
  }
  while (!stop_ && !(o_.stop_requested && o_.stop_requested())) {
    if (o_.max_training_episodes >= 0 && result_.training_episodes >= o_.max_training_episodes)
      break;
    if (paused_) {
      state_ = wire::ACTOR_PAUSED;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    std::optional<EvaluationRequest> evaluation;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!evaluations_.empty()) evaluation = evaluations_.front();
    }
    if (evaluation) {
      policy_ = CurrentPolicy();
      if (policy_) {
        state_ = wire::ACTOR_EVALUATING;
        EvaluationEpisode(*evaluation);
        continue;
      }
    }
    FlushBuffered();
    if (static_cast<int>(buffered_.size()) >= o_.config.max_buffered_episodes()) {
      // No learner to take them: wait for one instead of producing episodes to drop.
      state_ = wire::ACTOR_WAITING_FOR_WEIGHTS;
      chunk_writer_.WaitForMatchedReaders(1, std::chrono::milliseconds(100));
      continue;
    }
    if (!IntakeOpen()) {
      // The learner has more episodes than it can take in soon: leave it the CPU. Evaluation
      // requests and commands are looked at again within 50 ms.
      const auto t0 = Clock::now();
      gate_reader_.WaitForData(std::chrono::milliseconds(50));
      intake_closed_s_ += Seconds(Clock::now() - t0);
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      state_ = newest_ ? wire::ACTOR_TRAINING : wire::ACTOR_WAITING_FOR_WEIGHTS;
    }
    TrainingEpisode();
    FlushBuffered();
  }
  state_ = wire::ACTOR_STOPPING;
  stop_ = true;
  control.join();
  LogDelivery();
  result_.weights_refused = weights_refused_;
  WriteStatus(wire::ACTOR_STOPPING);  // the learner forgets this actor now, not after the lease
  status_writer_.WaitForAcknowledgments(std::chrono::milliseconds(500));
  chunk_writer_.WaitForAcknowledgments(std::chrono::milliseconds(500));
  spdlog::info(
      "actor {} stops: {} training and {} evaluation episodes sent, {} env steps, {} "
      "dropped unsent, {} failed; {:.1f} s waiting for the learner's intake to open",
      o_.actor_id, result_.training_episodes, result_.evaluation_episodes, result_.env_steps,
      result_.episodes_dropped_unsent, result_.failed_episodes, intake_closed_s_);
  return result_;
}

}  // namespace

uint64_t ActorTaskSeed(uint64_t config_seed, uint32_t actor_id) {
  return (config_seed != 0 ? config_seed : 7777) * 1000003ull + actor_id;
}

uint64_t ActorExplorationSeed(uint64_t config_seed, uint32_t actor_id) {
  // An odd multiplier times (id + 1) is one-to-one modulo 2^64, so actors of one config seed
  // never share a stream; the golden-ratio multiplier spreads the config seeds.
  const uint64_t per_actor = 0x5851F42D4C957F2Dull * (static_cast<uint64_t>(actor_id) + 1);
  return config_seed == 0 ? per_actor : config_seed * 0x9E3779B97F4A7C15ull + per_actor;
}

ActorNodeResult RunActorNode(const ActorNodeOptions& options,
                             std::unique_ptr<NavigationTask> task) {
  ActorNode node(options, std::move(task));
  return node.Run();
}

}  // namespace gw::actor
