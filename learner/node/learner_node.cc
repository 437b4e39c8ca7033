#include "learner/node/learner_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include "idl/dds/participant.h"
#include "learner/learning/learner.h"
#include "learner/learning/run_progress.h"
#include "learner/run/run_directory.h"
#include "learner/wire/episode_chunks.h"
#include "learner/wire/policy_weights.h"

namespace gw::learner {
namespace {

using Clock = std::chrono::steady_clock;
namespace wire = gw::rl::v1;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Finished episodes held while the rate limiter makes them wait, before chunks are left in DDS.
constexpr size_t kMaxWaitingEpisodes = 8;
// An evaluation request an actor has not started on (no result, not evaluating) is sent again.
constexpr double kEvaluationResendS = 5;
// Refusals logged in full; after that, one line per kLogEvery.
constexpr int64_t kLoggedRefusals = 20, kLogEvery = 100;

struct ActorInfo {
  Clock::time_point last_seen;
  uint32_t pid = 0;
  wire::ActorState state = wire::ACTOR_STARTING;
  uint64_t policy_version = 0;
  float env_steps_per_s = 0;
};

struct EvaluationShare {
  uint32_t assigned = 0, received = 0;
  uint64_t command_seq = 0;
  Clock::time_point sent_at;
};

struct OpenRound {
  EvaluationRound round;
  uint64_t min_policy_version = 0;
  uint32_t unassigned = 0;
  std::map<uint32_t, EvaluationShare> shares;
  std::set<std::pair<uint32_t, uint32_t>> seen;  // (actor, episode index)
  int64_t env_steps = 0;
};

class LearnerNode {
 public:
  explicit LearnerNode(const LearnerNodeOptions& o);
  LearnerNodeResult Run();

 private:
  void Restore();
  void LiftVersionAboveActors();
  void PollStatuses();
  void PollChunks();
  void IngestWaiting();
  void RunUpdates(Clock::duration budget);
  void PublishWeightsIfNew();
  void MaybeOpenRound();
  void AssignEvaluation();
  void PollEvalResults();
  void PublishStats();
  void Progress(double period_s);
  void Checkpoint(bool final);
  checkpoint::Progress ProgressState() const;
  void LogRefusal(const std::string& what);
  double WallS() const { return progress_.wall_offset_s + Seconds(Clock::now() - start_); }
  uint64_t NewestVersion() const {
    return static_cast<uint64_t>(learner_.counters().policy_version);
  }

  LearnerNodeOptions o_;
  EpisodeDims dims_;
  VectorF action_low_, action_high_;
  Learner learner_;
  RunDirectory run_;
  EpisodeAssembler assembler_;
  gw::dds::Participant participant_;
  gw::dds::Reader<wire::EpisodeChunk> chunk_reader_;
  gw::dds::Reader<wire::ActorStatus> status_reader_;
  gw::dds::Reader<wire::EvalResult> eval_reader_;
  gw::dds::Writer<wire::PolicyWeights> weights_writer_;
  gw::dds::Writer<wire::TrainingStats> stats_writer_;
  gw::dds::Writer<wire::ActorControl> control_writer_;

  Clock::time_point start_ = Clock::now();
  std::map<uint32_t, ActorInfo> actors_;
  std::deque<Episode> waiting_;
  int64_t published_version_ = -1;
  uint64_t next_command_seq_;
  RunProgress progress_;
  int64_t refusals_ = 0;
  double latest_success_rate_ = -1;
  std::optional<OpenRound> open_;
  std::deque<bool> recent_training_success_;
  std::vector<int64_t> staleness_;  // versions behind, per episode of this progress period
  LearnerNodeResult result_;
  // Loss accumulators and rates of the current period.
  double loss_critic_ = 0, loss_actor_ = 0, q_mean_ = 0;
  int64_t loss_count_ = 0, last_steps_ = 0, last_updates_ = 0;
  double stats_steps_per_s_ = 0, stats_updates_per_s_ = 0;
};

gw::dds::ParticipantOptions ParticipantFor(const gw::config::LearnerConfig& c) {
  gw::dds::ParticipantOptions p;
  p.domain_id = c.dds().domain_id();
  p.profile = c.dds().transport_profile();
  p.profiles_file = c.dds().profiles_file();
  p.name = "learner";
  return p;
}

LearnerNode::LearnerNode(const LearnerNodeOptions& o)
    : o_(o),
      dims_(TaskEpisodeDims(o.config.task())),
      learner_(
          o.config, dims_,
          [&] {
            TaskActionLimits(o.config.task(), &action_low_, &action_high_);
            return action_low_;
          }(),
          action_high_),
      run_(o.run_dir, o.resume, o.effective_config_text),
      assembler_(dims_, o.config.task().max_episode_steps()),
      participant_(ParticipantFor(o.config)),
      chunk_reader_(participant_.MakeReader<wire::EpisodeChunk>()),
      status_reader_(participant_.MakeReader<wire::ActorStatus>()),
      eval_reader_(participant_.MakeReader<wire::EvalResult>()),
      weights_writer_(participant_.MakeWriter<wire::PolicyWeights>()),
      stats_writer_(participant_.MakeWriter<wire::TrainingStats>()),
      control_writer_(participant_.MakeWriter<wire::ActorControl>()) {
  // Command numbers grow across learner restarts (an actor runs each number once): microseconds
  // of the wall clock at the start, then one per command.
  next_command_seq_ = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                                std::chrono::system_clock::now().time_since_epoch())
                                                .count());
  progress_.next_evaluation_at_episode = o.config.evaluation().every_training_episodes();
}

void LearnerNode::Restore() {
  const auto c = run_.ReadNewestCheckpoint();
  if (!c) return;
  RestoreCheckpoint(*c, &learner_);
  progress_ = RunProgress::FromCheckpoint(c->progress());
  spdlog::info(
      "resumed at {} updates, policy version {}, {} training episodes, {} env steps, replay {} "
      "transitions",
      learner_.counters().updates, learner_.counters().policy_version, progress_.training_episodes,
      progress_.training_env_steps, learner_.replay_transitions());
}

void LearnerNode::LiftVersionAboveActors() {
  // Actors that outlived the previous learner hold versions it published after its last
  // checkpoint; continue above them so a version number never means two networks.
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while (Clock::now() < deadline && !(o_.stop_requested && o_.stop_requested())) {
    PollStatuses();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  uint64_t highest = 0;
  for (const auto& [id, a] : actors_) highest = std::max(highest, a.policy_version);
  LearnerCounters c = learner_.counters();
  if (static_cast<int64_t>(highest) >= c.policy_version) {
    spdlog::info("actors hold policy version {}: continuing at {}", highest, highest + 1);
    c.policy_version = static_cast<int64_t>(highest) + 1;
    learner_.RestoreCounters(c);
  }
}

void LearnerNode::PollStatuses() {
  const auto now = Clock::now();
  while (auto s = status_reader_.TakeNext()) {
    auto [it, fresh] = actors_.try_emplace(s->actor_id());
    ActorInfo& a = it->second;
    if (fresh || a.pid != s->pid()) {
      spdlog::info("actor {} joined (pid {}, host {}, policy version {})", s->actor_id(), s->pid(),
                   s->hostname(), s->policy_version());
    }
    a.last_seen = now;
    a.pid = s->pid();
    a.state = s->state();
    a.policy_version = s->policy_version();
    a.env_steps_per_s = s->env_steps_per_s();
  }
  for (auto it = actors_.begin(); it != actors_.end();) {
    if (Seconds(now - it->second.last_seen) < o_.actor_lost_after_s &&
        it->second.state != wire::ACTOR_STOPPING) {
      ++it;
      continue;
    }
    const uint32_t id = it->first;
    const bool had_episode = assembler_.DropActor(id);
    const std::string discarded = had_episode ? ": its unfinished episode is discarded" : "";
    if (it->second.state == wire::ACTOR_STOPPING) {
      spdlog::info("actor {} stopped{}", id, discarded);
    } else {
      spdlog::warn("actor {} lost (no heartbeat for {:.1f} s){}", id,
                   Seconds(now - it->second.last_seen), discarded);
    }
    if (open_) {
      auto share = open_->shares.find(id);
      if (share != open_->shares.end()) {
        open_->unassigned += share->second.assigned - share->second.received;
        open_->shares.erase(share);
      }
    }
    it = actors_.erase(it);
  }
}

void LearnerNode::LogRefusal(const std::string& what) {
  ++refusals_;
  if (refusals_ <= kLoggedRefusals || refusals_ % kLogEvery == 0) {
    spdlog::warn("{} (refusal {})", what, refusals_);
  }
}

void LearnerNode::PollChunks() {
  while (waiting_.size() < kMaxWaitingEpisodes) {
    auto chunk = chunk_reader_.TakeNext();
    if (!chunk) return;
    EpisodeAssembler::Result r = assembler_.Add(*chunk, NewestVersion());
    if (!r.error.empty()) LogRefusal("chunk refused: " + r.error);
    if (!r.dropped.empty()) LogRefusal("episode dropped: " + r.dropped);
    if (r.episode) waiting_.push_back(std::move(*r.episode));
  }
}

void LearnerNode::IngestWaiting() {
  while (!waiting_.empty() &&
         learner_.AdmitInsert(waiting_.front().transitions(), std::chrono::milliseconds(0))) {
    Episode e = std::move(waiting_.front());
    waiting_.pop_front();
    if (const std::string error = learner_.Ingest(e); !error.empty()) {
      LogRefusal("episode refused: " + error);
      continue;
    }
    ++progress_.training_episodes;
    progress_.training_env_steps += e.transitions();
    const bool success = e.outcome == EpisodeOutcome::kSuccess;
    recent_training_success_.push_back(success);
    if (recent_training_success_.size() > 100) recent_training_success_.pop_front();
    staleness_.push_back(
        std::max<int64_t>(0, learner_.counters().policy_version - e.policy_version));
    run_.RecordEpisode(WallS(), false, progress_.training_episodes, e.outcome, e.transitions(), "",
                       e.policy_version, -1);
  }
}

void LearnerNode::RunUpdates(Clock::duration budget) {
  const auto until = Clock::now() + budget;
  while (Clock::now() < until) {
    const auto stats = learner_.Update(std::chrono::milliseconds(0));
    if (!stats) return;
    loss_critic_ += stats->critic_loss;
    loss_actor_ += stats->actor_loss;
    q_mean_ += stats->q_mean;
    ++loss_count_;
  }
}

void LearnerNode::PublishWeightsIfNew() {
  const auto policy = learner_.CurrentPolicy();
  if (policy->version == published_version_) return;
  if (weights_writer_.Write(ToPolicyWeights(*policy))) published_version_ = policy->version;
}

void LearnerNode::MaybeOpenRound() {
  if (open_ || progress_.training_episodes < progress_.next_evaluation_at_episode) return;
  open_.emplace();
  open_->round.round = ++progress_.evaluation_rounds;
  open_->round.training_env_steps = progress_.training_env_steps;
  open_->round.training_episodes = progress_.training_episodes;
  open_->min_policy_version = NewestVersion();
  open_->unassigned = static_cast<uint32_t>(o_.config.evaluation().episodes());
  progress_.next_evaluation_at_episode =
      progress_.training_episodes + o_.config.evaluation().every_training_episodes();
  spdlog::info("evaluation round {}: {} episodes over {} live actors (policy version {})",
               open_->round.round, open_->unassigned, actors_.size(), open_->min_policy_version);
}

void LearnerNode::AssignEvaluation() {
  if (!open_) return;
  const auto now = Clock::now();
  auto send = [&](uint32_t actor, EvaluationShare& share, uint32_t episodes) {
    wire::ActorControl c;
    c.actor_id(actor);
    c.command_seq(share.command_seq = next_command_seq_++);
    c.command(wire::CONTROL_EVALUATE);
    c.eval_episodes(episodes);
    c.eval_round(static_cast<uint64_t>(open_->round.round));
    control_writer_.Write(c);
    share.sent_at = now;
  };
  std::vector<uint32_t> live;
  for (const auto& [id, a] : actors_) {
    if (a.state != wire::ACTOR_STOPPING && a.state != wire::ACTOR_PAUSED) live.push_back(id);
  }
  if (open_->unassigned > 0 && !live.empty()) {
    // Spread evenly: each live actor gets its part on top of what it already has.
    const uint32_t n = open_->unassigned;
    for (size_t i = 0; i < live.size(); ++i) {
      const uint32_t part = n / live.size() + (i < n % live.size() ? 1 : 0);
      if (part == 0) continue;
      EvaluationShare& share = open_->shares[live[i]];
      share.assigned += part;
      send(live[i], share, share.assigned - share.received);
    }
    open_->unassigned = 0;
  }
  // A request an actor seems not to have received (matched after it was sent) goes again,
  // with a new number, for what is still missing.
  for (auto& [id, share] : open_->shares) {
    const auto a = actors_.find(id);
    if (share.received < share.assigned && a != actors_.end() &&
        a->second.state != wire::ACTOR_EVALUATING &&
        Seconds(now - share.sent_at) > kEvaluationResendS) {
      send(id, share, share.assigned - share.received);
    }
  }
}

void LearnerNode::PollEvalResults() {
  while (auto r = eval_reader_.TakeNext()) {
    if (!open_ || r->eval_round() != static_cast<uint64_t>(open_->round.round) ||
        r->policy_version() < open_->min_policy_version) {
      continue;  // another round's, or one of a previous learner's
    }
    auto share = open_->shares.find(r->actor_id());
    if (share == open_->shares.end() || share->second.received >= share->second.assigned ||
        !open_->seen.insert({r->actor_id(), r->episode_index()}).second) {
      continue;
    }
    const int outcome = static_cast<int>(r->outcome()) - 1;
    if (outcome < 0 || outcome >= kOutcomeCount) {
      LogRefusal("evaluation result with outcome " + std::to_string(outcome + 1) + " from actor " +
                 std::to_string(r->actor_id()));
      continue;
    }
    ++share->second.received;
    ++open_->round.outcomes[outcome];
    open_->env_steps += r->steps();
    ++progress_.evaluation_episodes;
    progress_.evaluation_env_steps += r->steps();
    run_.RecordEpisode(WallS(), true, progress_.evaluation_episodes,
                       static_cast<EpisodeOutcome>(outcome), static_cast<int>(r->steps()),
                       r->target_branch(), static_cast<int64_t>(r->policy_version()),
                       static_cast<int>(r->rotation_sign_changes_per_s() * r->time_s() + 0.5f));
  }
  if (!open_ || open_->round.episodes() < o_.config.evaluation().episodes()) return;
  EvaluationRound& round = open_->round;
  round.success_rate = static_cast<double>(round.outcomes[0]) / round.episodes();
  round.updates = learner_.counters().updates;
  round.wall_s = WallS();
  run_.RecordRound(round);
  run_.RedrawCurve();
  latest_success_rate_ = round.success_rate;
  progress_.best_success_rate = std::max(progress_.best_success_rate, round.success_rate);
  if (round.success_rate >= 0.9 && progress_.first_success_90_wall_s < 0) {
    progress_.first_success_90_wall_s = round.wall_s;
    progress_.first_success_90_env_steps = round.training_env_steps;
  }
  open_.reset();
}

void LearnerNode::PublishStats() {
  const LearnerCounters c = learner_.counters();
  const AssemblerCounters& a = assembler_.counters();
  wire::TrainingStats s;
  s.env_steps(static_cast<uint64_t>(progress_.training_env_steps));
  s.updates(static_cast<uint64_t>(c.updates));
  s.episodes(static_cast<uint64_t>(progress_.training_episodes));
  s.policy_version(static_cast<uint64_t>(c.policy_version));
  s.replay_transitions(static_cast<uint64_t>(learner_.replay_transitions()));
  s.chunks_rejected(static_cast<uint64_t>(a.chunks_rejected));
  s.episodes_dropped(static_cast<uint64_t>(a.episodes_dropped + c.rejected_episodes));
  s.eval_round(static_cast<uint64_t>(progress_.evaluation_rounds - (open_ ? 1 : 0)));
  s.success_rate(static_cast<float>(latest_success_rate_));
  s.env_steps_per_s(static_cast<float>(stats_steps_per_s_));
  s.updates_per_s(static_cast<float>(stats_updates_per_s_));
  const double n = std::max<int64_t>(loss_count_, 1);
  s.critic_loss(static_cast<float>(loss_critic_ / n));
  s.actor_loss(static_cast<float>(loss_actor_ / n));
  s.q_mean(static_cast<float>(q_mean_ / n));
  s.live_actors(static_cast<uint32_t>(actors_.size()));
  s.wall_time_s(WallS());
  stats_writer_.Write(s);
}

void LearnerNode::Progress(double period_s) {
  const LearnerCounters c = learner_.counters();
  MetricsRow m;
  m.wall_s = WallS();
  m.training_env_steps = progress_.training_env_steps;
  m.evaluation_env_steps = progress_.evaluation_env_steps;
  m.training_episodes = progress_.training_episodes;
  m.updates = c.updates;
  m.replay_transitions = learner_.replay_transitions();
  m.env_steps_per_s = stats_steps_per_s_ = (progress_.training_env_steps - last_steps_) / period_s;
  m.updates_per_s = stats_updates_per_s_ = (c.updates - last_updates_) / period_s;
  last_steps_ = progress_.training_env_steps;
  last_updates_ = c.updates;
  const double n = std::max<int64_t>(loss_count_, 1);
  m.critic_loss = loss_critic_ / n;
  m.actor_loss = loss_actor_ / n;
  m.q_mean = q_mean_ / n;
  for (bool s : recent_training_success_) m.train_success_rate_100 += s;
  if (!recent_training_success_.empty()) {
    m.train_success_rate_100 /= recent_training_success_.size();
  }
  m.eval_success_rate = latest_success_rate_;
  m.policy_version = c.policy_version;
  m.rejected_episodes = assembler_.counters().chunks_rejected + c.rejected_episodes;
  m.failed_episodes = assembler_.counters().episodes_dropped;
  std::string staleness = "-";
  if (!staleness_.empty()) {
    std::sort(staleness_.begin(), staleness_.end());
    staleness =
        Format("p50 %lld max %lld", static_cast<long long>(staleness_[staleness_.size() / 2]),
               static_cast<long long>(staleness_.back()));
  }
  m.extra = Format("live actors %zu | staleness %s | refused %lld", actors_.size(),
                   staleness.c_str(), static_cast<long long>(refusals_));
  staleness_.clear();
  run_.RecordMetrics(m);
  loss_critic_ = loss_actor_ = q_mean_ = 0;
  loss_count_ = 0;
}

checkpoint::Progress LearnerNode::ProgressState() const {
  return progress_.ToCheckpoint(open_.has_value(), WallS());
}

void LearnerNode::Checkpoint(bool final) {
  const auto& config = o_.config.checkpoint();
  if (final) {
    run_.WriteCheckpoint(learner_, ProgressState(), config.include_replay(), config.keep_last());
  } else {  // training goes on while the file is written
    run_.BeginCheckpoint(learner_, ProgressState(), config.include_replay(), config.keep_last());
  }
  spdlog::info("checkpoint holds replay {} transitions, {} updates, policy version {}",
               learner_.replay_transitions(), learner_.counters().updates,
               learner_.counters().policy_version);
}

LearnerNodeResult LearnerNode::Run() {
  Restore();
  if (o_.resume) LiftVersionAboveActors();
  last_steps_ = progress_.training_env_steps;
  last_updates_ = learner_.counters().updates;
  spdlog::info("learner on DDS domain {} ({}), run dir {} (observation {}, goal {}, action {})",
               participant_.domain_id(), participant_.profile(), o_.run_dir.string(),
               dims_.observation, dims_.goal_input, dims_.action);
  const auto invocation_start = Clock::now();
  auto last_progress = Clock::now(), last_stats = Clock::now(), last_checkpoint = Clock::now();
  while (true) {
    PollStatuses();
    PollChunks();
    IngestWaiting();
    RunUpdates(std::chrono::milliseconds(20));
    PublishWeightsIfNew();
    MaybeOpenRound();
    AssignEvaluation();
    PollEvalResults();
    const auto now = Clock::now();
    if (Seconds(now - last_stats) >= o_.config.stats_period_s()) {
      PublishStats();
      last_stats = now;
    }
    if (Seconds(now - last_progress) >= o_.progress_period_s) {
      Progress(Seconds(now - last_progress));
      last_progress = now;
      run_.RedrawCurve();
    }
    if (Seconds(now - last_checkpoint) >= o_.config.checkpoint().every_s()) {
      Checkpoint(/*final=*/false);
      last_checkpoint = Clock::now();
    }
    if (latest_success_rate_ >= o_.stop_at_success_rate) {
      spdlog::info("success rate {:.1f} % reached the stop level", 100 * latest_success_rate_);
      break;
    }
    if (Seconds(now - invocation_start) >= o_.max_wall_s) break;
    if (o_.stop_requested && o_.stop_requested()) {
      spdlog::info("stop requested: writing a final checkpoint");
      break;
    }
    // Nothing to learn from yet: wait for data rather than spin.
    if (!learner_.CanUpdate() && waiting_.empty()) {
      chunk_reader_.WaitForData(std::chrono::milliseconds(5));
    }
  }
  // Episodes already reassembled are data: keep what the rate limiter lets in.
  IngestWaiting();
  Progress(std::max(1e-3, Seconds(Clock::now() - last_progress)));
  run_.RedrawCurve();
  Checkpoint(/*final=*/true);
  run_.ExportPolicy(*learner_.CurrentPolicy());
  result_.training_env_steps = progress_.training_env_steps;
  result_.first_success_90_wall_s = progress_.first_success_90_wall_s;
  result_.first_success_90_env_steps = progress_.first_success_90_env_steps;
  result_.updates = learner_.counters().updates;
  result_.wall_s = WallS();
  return result_;
}

}  // namespace

LearnerNodeResult RunLearnerNode(const LearnerNodeOptions& options) {
  LearnerNode node(options);
  return node.Run();
}

}  // namespace gw::learner
