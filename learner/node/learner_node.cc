#include "learner/node/learner_node.h"

#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include "idl/config/task_fingerprint.h"
#include "idl/dds/participant.h"
#include "learner/node/ingest_gate_rule.h"
#include "learner/run/training_run.h"
#include "learner/wire/episode_chunks.h"
#include "learner/wire/policy_weights.h"

namespace gw::learner {
namespace {

using Clock = std::chrono::steady_clock;
namespace wire = gw::rl::v2;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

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
  uint64_t task_fingerprint = 0;  // its chunks are refused unless it is the learner's
};

struct EvaluationShare {
  uint32_t assigned = 0, received = 0;
  uint64_t command_seq = 0;
  Clock::time_point sent_at;
};

// How the open evaluation round (TrainingRun's schedule) is spread over the actors.
struct RoundAssignment {
  int64_t round = 0;
  uint64_t min_policy_version = 0;
  uint32_t unassigned = 0;
  std::map<uint32_t, EvaluationShare> shares;
  std::set<std::pair<uint32_t, uint32_t>> seen;  // (actor, episode index)
};

class LearnerNode {
 public:
  explicit LearnerNode(const LearnerNodeOptions& o);
  LearnerNodeResult Run();

 private:
  void LiftVersionAboveActors();
  void PollStatuses();
  void PollChunks();
  // Testbench episodes (gw-testbench --stream-to-learner): their own topic and assembler, into
  // the replay at once (a few per minute, nothing for the rate limiter to pace), counted apart.
  void PollBenchChunks();
  void IngestWaiting();
  // Opens or closes gw/rl/IngestGate by IngestGateRule for the episodes now waiting.
  void UpdateIngestGate(bool publish_anyway = false);
  void RunUpdates(Clock::duration budget);
  void PublishWeightsIfNew();
  void MaybeOpenRound();
  void AssignEvaluation();
  void PollEvalResults();
  void PublishStats();
  MetricsRow PeriodMetrics(double period_s);
  void LogRefusal(const std::string& what);
  // An actor's ActorStatus names a task other than the learner's: one error line with the
  // fields that differ.
  void ReportOtherTask(const wire::ActorStatus& status);
  uint64_t NewestVersion() const {
    return static_cast<uint64_t>(learner_.counters().policy_version);
  }

  LearnerNodeOptions o_;
  uint64_t task_fingerprint_;
  TrainingRun run_;
  Learner& learner_;
  const EpisodeDims& dims_;
  EpisodeAssembler assembler_;
  EpisodeAssembler bench_assembler_;
  gw::dds::Participant participant_;
  gw::dds::Reader<wire::EpisodeChunk> chunk_reader_;
  gw::dds::Reader<wire::EpisodeChunk> bench_chunk_reader_;
  gw::dds::Reader<wire::ActorStatus> status_reader_;
  gw::dds::Reader<wire::EvalResult> eval_reader_;
  gw::dds::Writer<wire::PolicyWeights> weights_writer_;
  gw::dds::Writer<wire::TrainingStats> stats_writer_;
  gw::dds::Writer<wire::ActorControl> control_writer_;
  gw::dds::Writer<wire::IngestGate> gate_writer_;

  std::map<uint32_t, ActorInfo> actors_;
  std::deque<Episode> waiting_;
  IngestGateRule gate_;
  uint64_t gate_seq_ = 0;
  int64_t gate_closings_ = 0;  // of this progress period
  int64_t published_version_ = -1;
  uint64_t next_command_seq_;
  int64_t refusals_ = 0;
  std::optional<RoundAssignment> open_;
  std::vector<int64_t> staleness_;  // versions behind, per episode of this progress period
  int64_t bench_episodes_ = 0, bench_successes_ = 0, bench_transitions_ = 0;
};

TrainingRunOptions RunOptionsFor(const LearnerNodeOptions& o) {
  TrainingRunOptions r;
  r.config = o.config;
  r.dims = TaskEpisodeDims(o.config.task());
  TaskActionLimits(o.config.task(), &r.action_low, &r.action_high);
  r.run_dir = o.run_dir;
  r.resume = o.resume;
  r.effective_config_text = o.effective_config_text;
  return r;
}

LearnerNode::LearnerNode(const LearnerNodeOptions& o)
    : o_(o),
      task_fingerprint_(gw::config::TaskFingerprint(o.config.task())),
      run_(RunOptionsFor(o)),
      learner_(run_.learner()),
      dims_(run_.dims()),
      assembler_(dims_, o.config.task().max_episode_steps(), task_fingerprint_),
      bench_assembler_(dims_, o.config.task().max_episode_steps(), task_fingerprint_),
      participant_(gw::dds::ParticipantOptionsFor(o.config.dds(), "learner")),
      chunk_reader_(participant_.MakeReader<wire::EpisodeChunk>()),
      bench_chunk_reader_(
          participant_.MakeReaderOnTopic<wire::EpisodeChunk>(gw::dds::kBenchEpisodeChunkTopic)),
      status_reader_(participant_.MakeReader<wire::ActorStatus>()),
      eval_reader_(participant_.MakeReader<wire::EvalResult>()),
      weights_writer_(participant_.MakeWriter<wire::PolicyWeights>()),
      stats_writer_(participant_.MakeWriter<wire::TrainingStats>()),
      control_writer_(participant_.MakeWriter<wire::ActorControl>()),
      gate_writer_(participant_.MakeWriter<wire::IngestGate>()) {
  // Command numbers grow across learner restarts (an actor runs each number once): microseconds
  // of the wall clock at the start, then one per command.
  next_command_seq_ = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                                std::chrono::system_clock::now().time_since_epoch())
                                                .count());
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
    if (fresh || a.pid != s->pid() || a.task_fingerprint != s->task_fingerprint()) {
      spdlog::info("actor {} joined (pid {}, host {}, policy version {})", s->actor_id(), s->pid(),
                   s->hostname(), s->policy_version());
      if (s->task_fingerprint() != task_fingerprint_) ReportOtherTask(*s);
    }
    a.last_seen = now;
    a.pid = s->pid();
    a.state = s->state();
    a.policy_version = s->policy_version();
    a.env_steps_per_s = s->env_steps_per_s();
    a.task_fingerprint = s->task_fingerprint();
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

void LearnerNode::ReportOtherTask(const wire::ActorStatus& s) {
  gw::config::TaskConfig theirs;
  std::string differences = "its task text cannot be read";
  if (google::protobuf::TextFormat::ParseFromString(s.task_config(), &theirs)) {
    differences = gw::config::TaskDifferences(o_.config.task(), theirs);
    if (differences.empty()) differences = "no field differs in its text (a different build?)";
  }
  spdlog::error(
      "actor {} (pid {}, host {}) runs another task (fingerprint {}, the learner's {}): its "
      "chunks are refused and it gets no evaluation episodes; learner -> actor: {}",
      s.actor_id(), s.pid(), s.hostname(), gw::config::TaskFingerprintText(s.task_fingerprint()),
      gw::config::TaskFingerprintText(task_fingerprint_), differences);
}

void LearnerNode::LogRefusal(const std::string& what) {
  ++refusals_;
  if (refusals_ <= kLoggedRefusals || refusals_ % kLogEvery == 0) {
    spdlog::warn("{} (refusal {})", what, refusals_);
  }
}

void LearnerNode::PollChunks() {
  while (waiting_.size() < IngestGateRule::TakeLimit(actors_.size())) {
    auto chunk = chunk_reader_.TakeNext();
    if (!chunk) return;
    EpisodeAssembler::Result r = assembler_.Add(*chunk, NewestVersion());
    if (!r.error.empty()) LogRefusal("chunk refused: " + r.error);
    if (!r.dropped.empty()) LogRefusal("episode dropped: " + r.dropped);
    if (r.episode) waiting_.push_back(std::move(*r.episode));
  }
}

void LearnerNode::PollBenchChunks() {
  while (auto chunk = bench_chunk_reader_.TakeNext()) {
    EpisodeAssembler::Result r = bench_assembler_.Add(*chunk, NewestVersion());
    if (!r.error.empty()) LogRefusal("bench chunk refused: " + r.error);
    if (!r.dropped.empty()) LogRefusal("bench episode dropped: " + r.dropped);
    if (!r.episode) continue;
    const Episode& e = *r.episode;
    if (const std::string error = learner_.Ingest(e); !error.empty()) {
      LogRefusal("bench episode refused: " + error);
      continue;
    }
    ++bench_episodes_;
    bench_successes_ += e.outcome == EpisodeOutcome::kSuccess;
    bench_transitions_ += e.transitions();
    spdlog::info(
        "bench episode {} ({}, {} transitions, policy v{}) in the replay: {} bench "
        "episodes, {} successes, {} transitions, apart from the actors' counts",
        bench_episodes_, OutcomeName(e.outcome), e.transitions(), e.policy_version, bench_episodes_,
        bench_successes_, bench_transitions_);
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
    run_.RecordTrainingEpisode(e);
    staleness_.push_back(
        std::max<int64_t>(0, learner_.counters().policy_version - e.policy_version));
  }
}

void LearnerNode::UpdateIngestGate(bool publish_anyway) {
  const bool changed = gate_.Update(waiting_.size(), actors_.size());
  if (!changed && !publish_anyway) return;
  gate_closings_ += changed && !gate_.open();
  wire::IngestGate g;
  g.open(gate_.open());
  g.waiting_episodes(static_cast<uint32_t>(waiting_.size()));
  g.close_at_episodes(static_cast<uint32_t>(IngestGateRule::CloseAt(actors_.size())));
  g.open_at_episodes(static_cast<uint32_t>(IngestGateRule::OpenAt(actors_.size())));
  g.gate_seq(++gate_seq_);
  // Keep-last 1 and reliable: an actor that missed a change gets the newest state in a repair.
  gate_writer_.Write(g);
}

void LearnerNode::RunUpdates(Clock::duration budget) {
  const auto until = Clock::now() + budget;
  while (Clock::now() < until) {
    if (!run_.Update(std::chrono::milliseconds(0))) return;
  }
}

void LearnerNode::PublishWeightsIfNew() {
  const auto policy = learner_.CurrentPolicy();
  if (policy->version == published_version_) return;
  wire::PolicyWeights weights = ToPolicyWeights(*policy);
  weights.task_fingerprint(task_fingerprint_);
  if (weights_writer_.Write(weights)) published_version_ = policy->version;
}

void LearnerNode::MaybeOpenRound() {
  const EvaluationRound* opened = run_.MaybeOpenRound(run_.progress().training_episodes);
  if (!opened) return;
  open_.emplace();
  open_->round = opened->round;
  open_->min_policy_version = NewestVersion();
  open_->unassigned = static_cast<uint32_t>(run_.schedule().episodes_per_round());
  spdlog::info("evaluation round {}: {} episodes over {} live actors (policy version {})",
               open_->round, open_->unassigned, actors_.size(), open_->min_policy_version);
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
    c.eval_round(static_cast<uint64_t>(open_->round));
    control_writer_.Write(c);
    share.sent_at = now;
  };
  std::vector<uint32_t> live;
  for (const auto& [id, a] : actors_) {
    if (a.state != wire::ACTOR_STOPPING && a.state != wire::ACTOR_PAUSED &&
        a.task_fingerprint == task_fingerprint_) {
      live.push_back(id);
    }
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
    if (!open_ || r->eval_round() != static_cast<uint64_t>(open_->round) ||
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
    const bool round_done =
        run_.RecordEvaluationEpisode(
                open_->round, static_cast<EpisodeOutcome>(outcome), static_cast<int>(r->steps()),
                r->target_branch(), static_cast<int64_t>(r->policy_version()),
                static_cast<int>(r->rotation_sign_changes_per_s() * r->time_s() + 0.5f))
            .has_value();
    if (round_done) {
      open_.reset();
      return;
    }
  }
}

void LearnerNode::PublishStats() {
  const LearnerCounters c = learner_.counters();
  const AssemblerCounters& a = assembler_.counters();
  wire::TrainingStats s;
  const RunProgress& progress = run_.progress();
  s.env_steps(static_cast<uint64_t>(progress.training_env_steps));
  s.updates(static_cast<uint64_t>(c.updates));
  s.episodes(static_cast<uint64_t>(progress.training_episodes));
  s.policy_version(static_cast<uint64_t>(c.policy_version));
  s.replay_transitions(static_cast<uint64_t>(learner_.replay_transitions()));
  s.chunks_rejected(static_cast<uint64_t>(a.chunks_rejected));
  s.episodes_dropped(static_cast<uint64_t>(a.episodes_dropped + c.rejected_episodes));
  s.eval_round(static_cast<uint64_t>(run_.schedule().rounds_started() -
                                     (run_.schedule().is_open() ? 1 : 0)));
  s.success_rate(static_cast<float>(run_.latest_success_rate()));
  s.env_steps_per_s(static_cast<float>(run_.env_steps_per_s()));
  s.updates_per_s(static_cast<float>(run_.updates_per_s()));
  s.critic_loss(static_cast<float>(run_.mean_critic_loss()));
  s.actor_loss(static_cast<float>(run_.mean_actor_loss()));
  s.q_mean(static_cast<float>(run_.mean_q()));
  s.live_actors(static_cast<uint32_t>(actors_.size()));
  s.wall_time_s(run_.WallS());
  stats_writer_.Write(s);
}

MetricsRow LearnerNode::PeriodMetrics(double period_s) {
  MetricsRow m = run_.PeriodMetrics(period_s);
  m.rejected_episodes += assembler_.counters().chunks_rejected;
  m.failed_episodes = assembler_.counters().episodes_dropped;
  std::string staleness = "-";
  if (!staleness_.empty()) {
    std::sort(staleness_.begin(), staleness_.end());
    staleness =
        Format("p50 %lld max %lld", static_cast<long long>(staleness_[staleness_.size() / 2]),
               static_cast<long long>(staleness_.back()));
  }
  m.extra = Format(
      "live actors %zu | staleness %s | refused %lld | bench episodes %lld | waiting %zu, "
      "intake closed %lld times",
      actors_.size(), staleness.c_str(), static_cast<long long>(refusals_),
      static_cast<long long>(bench_episodes_), waiting_.size(),
      static_cast<long long>(gate_closings_));
  staleness_.clear();
  gate_closings_ = 0;
  return m;
}

LearnerNodeResult LearnerNode::Run() {
  run_.Restore();
  if (o_.resume) LiftVersionAboveActors();
  spdlog::info("learner on DDS domain {} ({}), run dir {} (observation {}, goal {}, action {})",
               participant_.domain_id(), participant_.profile(), o_.run_dir.string(),
               dims_.observation, dims_.goal_input, dims_.action);
  StopConditions stop;
  stop.max_wall_s = o_.max_wall_s;
  stop.stop_at_success_rate = o_.stop_at_success_rate;
  stop.stop_requested = o_.stop_requested;
  const auto invocation_start = Clock::now();
  auto last_progress = Clock::now(), last_stats = Clock::now();
  UpdateIngestGate(/*publish_anyway=*/true);  // open: replaces what a previous learner left
  while (true) {
    PollStatuses();
    PollChunks();
    PollBenchChunks();
    IngestWaiting();
    UpdateIngestGate();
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
      run_.RecordMetrics(PeriodMetrics(Seconds(now - last_progress)));
      last_progress = now;
    }
    if (run_.CheckpointDue()) run_.Checkpoint(/*final=*/false, run_.ProgressState());
    if (run_.StopReached(stop, Seconds(now - invocation_start))) break;
    // Nothing to learn from yet: wait for data rather than spin.
    if (!learner_.CanUpdate() && waiting_.empty()) {
      chunk_reader_.WaitForData(std::chrono::milliseconds(5));
    }
  }
  // Episodes already reassembled are data: keep what the rate limiter lets in.
  IngestWaiting();
  return run_.Finish(PeriodMetrics(std::max(1e-3, Seconds(Clock::now() - last_progress))));
}

}  // namespace

LearnerNodeResult RunLearnerNode(const LearnerNodeOptions& options) {
  LearnerNode node(options);
  return node.Run();
}

}  // namespace gw::learner
