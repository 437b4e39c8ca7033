#include "learner/wire/episode_chunks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "idl/config/task_fingerprint.h"

namespace gw::learner {
namespace {

using gw::rl::v2::EpisodeChunk;

// Fixed fields and sequence headers of a serialised chunk, with room to spare (CDR: 4-byte
// alignment, a length per sequence).
constexpr int kChunkOverheadBytes = 256;

int GoalRowWidth(const EpisodeDims& d) { return d.goal_input + d.goal; }

// Column t of the episode's goal matrices as one wire row [goal_input | goal].
void AppendGoalRow(const Episode& e, int t, std::vector<float>* out) {
  for (int i = 0; i < e.achieved_goal_inputs.rows(); ++i)
    out->push_back(e.achieved_goal_inputs(i, t));
  for (int i = 0; i < e.achieved_goals.rows(); ++i) out->push_back(e.achieved_goals(i, t));
}

void AppendColumn(const MatrixF& m, int t, std::vector<float>* out) {
  for (int i = 0; i < m.rows(); ++i) out->push_back(m(i, t));
}

bool AllFinite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

std::string SizeError(const char* field, size_t got, size_t want) {
  return std::string(field) + " holds " + std::to_string(got) + " values, expected " +
         std::to_string(want);
}

}  // namespace

gw::rl::v2::EpisodeOutcome ToWireOutcome(EpisodeOutcome outcome) {
  // The IDL's values are the learner's plus one (OUTCOME_NONE comes first).
  return static_cast<gw::rl::v2::EpisodeOutcome>(static_cast<int>(outcome) + 1);
}

std::vector<EpisodeChunk> SplitEpisode(const Episode& e, const EpisodeDims& dims,
                                       uint64_t task_fingerprint, uint32_t actor_id,
                                       uint64_t episode_id, uint64_t* next_chunk_seq,
                                       int max_chunk_bytes) {
  if (const std::string error = CheckEpisode(e, dims); !error.empty()) {
    throw std::invalid_argument("SplitEpisode: " + error);
  }
  const int goal_width = GoalRowWidth(dims);
  const int row_bytes = 4 * (dims.observation + goal_width + dims.action);
  // The last chunk also carries the final observation and goal, every chunk the target.
  const int budget =
      max_chunk_bytes - kChunkOverheadBytes - 4 * (dims.observation + 2 * goal_width);
  const int rows_per_chunk = budget / row_bytes;
  if (rows_per_chunk < 1) {
    throw std::invalid_argument("SplitEpisode: max_chunk_bytes " + std::to_string(max_chunk_bytes) +
                                " cannot hold one step of " + std::to_string(row_bytes) + " bytes");
  }
  std::vector<float> desired;
  for (float v : e.goal_input) desired.push_back(v);
  for (float v : e.goal) desired.push_back(v);

  std::vector<EpisodeChunk> chunks;
  const int steps = e.transitions();
  for (int first = 0; first < steps; first += rows_per_chunk) {
    const int rows = std::min(rows_per_chunk, steps - first);
    EpisodeChunk c;
    c.actor_id(actor_id);
    c.chunk_seq((*next_chunk_seq)++);
    c.episode_id(episode_id);
    c.first_step(static_cast<uint32_t>(first));
    c.is_last(first + rows == steps);
    c.outcome(c.is_last() ? ToWireOutcome(e.outcome) : gw::rl::v2::OUTCOME_NONE);
    c.policy_version(static_cast<uint64_t>(e.policy_version));
    c.task_fingerprint(task_fingerprint);
    c.observation_dim(static_cast<uint16_t>(dims.observation));
    c.goal_dim(static_cast<uint16_t>(goal_width));
    c.action_dim(static_cast<uint16_t>(dims.action));
    c.num_steps(static_cast<uint32_t>(rows));
    c.desired_goal(desired);
    for (int t = first; t < first + rows; ++t) {
      AppendColumn(e.observations, t, &c.observation());
      AppendGoalRow(e, t, &c.achieved_goal());
      AppendColumn(e.actions, t, &c.action());
    }
    if (c.is_last()) {
      AppendColumn(e.observations, steps, &c.final_observation());
      AppendGoalRow(e, steps, &c.final_achieved_goal());
    }
    chunks.push_back(std::move(c));
  }
  return chunks;
}

EpisodeAssembler::EpisodeAssembler(const EpisodeDims& dims, int max_episode_steps,
                                   uint64_t task_fingerprint)
    : dims_(dims), max_episode_steps_(max_episode_steps), task_fingerprint_(task_fingerprint) {}

std::string EpisodeAssembler::Check(const EpisodeChunk& c, uint64_t newest_policy_version) const {
  if (c.task_fingerprint() != task_fingerprint_) {
    return "task fingerprint " + gw::config::TaskFingerprintText(c.task_fingerprint()) +
           " is not the learner's " + gw::config::TaskFingerprintText(task_fingerprint_) +
           " (the actor runs another task config)";
  }
  const size_t goal_width = GoalRowWidth(dims_);
  if (c.observation_dim() != dims_.observation || c.goal_dim() != goal_width ||
      c.action_dim() != dims_.action) {
    return "dimensions (observation " + std::to_string(c.observation_dim()) + ", goal " +
           std::to_string(c.goal_dim()) + ", action " + std::to_string(c.action_dim()) +
           ") differ from the task's (" + std::to_string(dims_.observation) + ", " +
           std::to_string(goal_width) + ", " + std::to_string(dims_.action) + ")";
  }
  const size_t n = c.num_steps();
  if (n < 1) return "a chunk without steps";
  if (c.first_step() + n > static_cast<size_t>(max_episode_steps_)) {
    return "steps " + std::to_string(c.first_step()) + ".." + std::to_string(c.first_step() + n) +
           " exceed the episode limit of " + std::to_string(max_episode_steps_);
  }
  if (c.desired_goal().size() != goal_width)
    return SizeError("desired_goal", c.desired_goal().size(), goal_width);
  if (c.observation().size() != n * dims_.observation)
    return SizeError("observation", c.observation().size(), n * dims_.observation);
  if (c.achieved_goal().size() != n * goal_width)
    return SizeError("achieved_goal", c.achieved_goal().size(), n * goal_width);
  if (c.action().size() != n * dims_.action)
    return SizeError("action", c.action().size(), n * dims_.action);
  const size_t final_obs = c.is_last() ? dims_.observation : 0;
  const size_t final_goal = c.is_last() ? goal_width : 0;
  if (c.final_observation().size() != final_obs)
    return SizeError("final_observation", c.final_observation().size(), final_obs);
  if (c.final_achieved_goal().size() != final_goal)
    return SizeError("final_achieved_goal", c.final_achieved_goal().size(), final_goal);
  if (c.is_last() != (c.outcome() != gw::rl::v2::OUTCOME_NONE)) {
    return "outcome " + std::to_string(static_cast<int>(c.outcome())) +
           (c.is_last() ? " on the last chunk" : " before the last chunk");
  }
  if (c.outcome() == gw::rl::v2::OUTCOME_SIM_ERROR) return "an episode the simulator failed";
  if (static_cast<int>(c.outcome()) > static_cast<int>(gw::rl::v2::OUTCOME_SIM_ERROR)) {
    return "unknown outcome " + std::to_string(static_cast<int>(c.outcome()));
  }
  for (const auto* v : {&c.desired_goal(), &c.observation(), &c.achieved_goal(), &c.action(),
                        &c.final_observation(), &c.final_achieved_goal()}) {
    if (!AllFinite(*v)) return "non-finite values";
  }
  if (!std::all_of(c.action().begin(), c.action().end(),
                   [](float a) { return a >= -1.0f && a <= 1.0f; })) {
    return "actions outside [-1, 1]";
  }
  if (c.policy_version() > newest_policy_version) {
    return "policy version " + std::to_string(c.policy_version()) +
           " was never published (newest " + std::to_string(newest_policy_version) + ")";
  }
  return "";
}

EpisodeAssembler::Result EpisodeAssembler::Refuse(ActorStream* stream, std::string error) {
  ++counters_.chunks_rejected;
  if (stream->partial) {
    ++counters_.episodes_dropped;
    stream->partial.reset();
  }
  return {std::nullopt, std::move(error), ""};
}

EpisodeAssembler::Result EpisodeAssembler::Add(const EpisodeChunk& c,
                                               uint64_t newest_policy_version) {
  ActorStream& s = streams_[c.actor_id()];
  const bool first_contact = !s.seen;
  s.seen = true;
  const uint64_t expected_seq = s.next_chunk_seq;
  s.next_chunk_seq = c.chunk_seq() + 1;
  if (std::string error = Check(c, newest_policy_version); !error.empty()) {
    if (c.task_fingerprint() != task_fingerprint_) ++counters_.chunks_of_another_task;
    return Refuse(&s, "actor " + std::to_string(c.actor_id()) + " chunk " +
                          std::to_string(c.chunk_seq()) + ": " + error);
  }
  std::string dropped;
  if (!first_contact && c.chunk_seq() != expected_seq) {
    dropped = c.chunk_seq() == 0 ? "actor " + std::to_string(c.actor_id()) + " restarted"
                                 : "actor " + std::to_string(c.actor_id()) + ": chunk " +
                                       std::to_string(c.chunk_seq()) + " where " +
                                       std::to_string(expected_seq) + " was due (chunks lost)";
    if (s.partial) {
      ++counters_.episodes_dropped;
      s.partial.reset();
    }
    // A chunk that begins an episode is still good; one from the middle cannot be used.
    if (c.first_step() != 0) return Refuse(&s, dropped);
  }
  if (c.first_step() == 0) {
    if (s.partial) {  // the last chunk of the previous episode never came
      ++counters_.episodes_dropped;
      s.partial.reset();
    }
    s.partial = Partial{};  // not emplace(): clang finds Partial not default-constructible here
    s.partial->episode_id = c.episode_id();
    s.partial->policy_version = c.policy_version();
    s.partial->desired_goal = c.desired_goal();
  } else if (!s.partial) {
    // The middle of an episode that began before this learner listened: skipped, not an error.
    ++counters_.chunks_skipped;
    return {};
  } else if (c.episode_id() != s.partial->episode_id || c.first_step() != s.partial->steps ||
             c.desired_goal() != s.partial->desired_goal) {
    return Refuse(&s, "actor " + std::to_string(c.actor_id()) + " chunk " +
                          std::to_string(c.chunk_seq()) + " does not continue episode " +
                          std::to_string(s.partial->episode_id) + " at step " +
                          std::to_string(s.partial->steps));
  }
  Partial& p = *s.partial;
  p.observation.insert(p.observation.end(), c.observation().begin(), c.observation().end());
  p.achieved_goal.insert(p.achieved_goal.end(), c.achieved_goal().begin(), c.achieved_goal().end());
  p.action.insert(p.action.end(), c.action().begin(), c.action().end());
  p.steps += c.num_steps();
  p.policy_version = std::max(p.policy_version, c.policy_version());
  ++counters_.chunks_accepted;
  if (!c.is_last()) return {std::nullopt, "", dropped};
  Episode e = Finish(p, c);
  s.partial.reset();
  if (std::string error = CheckEpisode(e, dims_); !error.empty()) {
    ++counters_.episodes_dropped;
    return {std::nullopt, "", "actor " + std::to_string(c.actor_id()) + ": " + error};
  }
  ++counters_.episodes_completed;
  return {std::move(e), "", dropped};
}

Episode EpisodeAssembler::Finish(const Partial& p, const EpisodeChunk& last) const {
  const int T = static_cast<int>(p.steps);
  const int gi = dims_.goal_input, g = dims_.goal, w = gi + g;
  Episode e;
  e.observations.resize(dims_.observation, T + 1);
  e.achieved_goal_inputs.resize(gi, T + 1);
  e.achieved_goals.resize(g, T + 1);
  e.actions.resize(dims_.action, T);
  for (int t = 0; t <= T; ++t) {
    const float* obs = t < T ? &p.observation[static_cast<size_t>(t) * dims_.observation]
                             : last.final_observation().data();
    const float* goal =
        t < T ? &p.achieved_goal[static_cast<size_t>(t) * w] : last.final_achieved_goal().data();
    for (int i = 0; i < dims_.observation; ++i) e.observations(i, t) = obs[i];
    for (int i = 0; i < gi; ++i) e.achieved_goal_inputs(i, t) = goal[i];
    for (int i = 0; i < g; ++i) e.achieved_goals(i, t) = goal[gi + i];
    if (t < T) {
      for (int i = 0; i < dims_.action; ++i)
        e.actions(i, t) = p.action[static_cast<size_t>(t) * dims_.action + i];
    }
  }
  e.goal_input.resize(gi);
  e.goal.resize(g);
  for (int i = 0; i < gi; ++i) e.goal_input[i] = p.desired_goal[i];
  for (int i = 0; i < g; ++i) e.goal[i] = p.desired_goal[gi + i];
  e.outcome = static_cast<EpisodeOutcome>(static_cast<int>(last.outcome()) - 1);
  e.policy_version = static_cast<int64_t>(p.policy_version);
  e.source_actor = last.actor_id();
  e.source_episode = static_cast<int64_t>(p.episode_id);
  return e;
}

bool EpisodeAssembler::DropActor(uint32_t actor_id) {
  auto it = streams_.find(actor_id);
  if (it == streams_.end()) return false;
  const bool had = it->second.partial.has_value();
  if (had) ++counters_.episodes_dropped;
  streams_.erase(it);  // a restarted actor starts a new stream
  return had;
}

int EpisodeAssembler::unfinished_episodes() const {
  int n = 0;
  for (const auto& [id, s] : streams_) n += s.partial.has_value();
  return n;
}

}  // namespace gw::learner
