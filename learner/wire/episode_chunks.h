// Episodes on the wire: an Episode split into gw::rl::v2::EpisodeChunks by the actor, and put
// back together, per actor and with every check, by the learner.
//
// Goal layout on the wire: EpisodeChunk carries one goal block per step, goal_dim wide. A
// learner Episode keeps each goal twice (as the networks see it and as the reward is computed
// from it, learner/learning/episode.h), so the wire's goal row is [goal_input | goal]:
// goal_dim = dims.goal_input + dims.goal, for desired_goal, achieved_goal and
// final_achieved_goal alike.
//
// Every chunk holds at least one row; the last one (is_last) carries the outcome and the state
// after the last action. Chunks stay within max_chunk_bytes of serialised payload.
//
// EpisodeAssembler (learner side) accepts a chunk only if it is of the learner's task (the same
// task fingerprint) and well formed (dimensions, array
// sizes, finite values, actions in [-1, 1], outcome only on the last chunk, at most
// max_episode_steps rows, a policy version the learner has published) and continues the
// actor's sequence: chunk_seq one more than the actor's previous chunk, first_step where the
// episode stood, the same episode id and target. Anything else drops the actor's unfinished
// episode (never inserting half of one) and is counted. chunk_seq 0 from an actor already seen
// means the actor restarted: its unfinished episode is dropped, the new one starts. The first
// chunk seen from an actor may carry any chunk_seq (the learner may have restarted), but an
// episode is only taken from its first step.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gw_rl.h"
#include "learner/learning/episode.h"

namespace gw::learner {

// Splits `episode` into chunks numbered from *next_chunk_seq (advanced past them). Throws
// std::invalid_argument if the episode does not fit `dims` or a single row exceeds the budget.
// Every chunk carries `task_fingerprint` (gw::config::TaskFingerprint of the actor's task).
std::vector<gw::rl::v2::EpisodeChunk> SplitEpisode(const Episode& episode, const EpisodeDims& dims,
                                                   uint64_t task_fingerprint, uint32_t actor_id,
                                                   uint64_t episode_id, uint64_t* next_chunk_seq,
                                                   int max_chunk_bytes);

gw::rl::v2::EpisodeOutcome ToWireOutcome(EpisodeOutcome outcome);

struct AssemblerCounters {
  int64_t chunks_accepted = 0;
  int64_t chunks_rejected = 0;         // malformed, out of sequence, or of another task
  int64_t chunks_of_another_task = 0;  // of those, the ones whose task fingerprint differs
  int64_t chunks_skipped = 0;   // the rest of an episode begun before the learner listened
  int64_t episodes_completed = 0;
  int64_t episodes_dropped = 0;  // unfinished episodes discarded (gap, restart, lost actor)
};

class EpisodeAssembler {
 public:
  // Chunks must carry `task_fingerprint`, the learner's (gw::config::TaskFingerprint).
  EpisodeAssembler(const EpisodeDims& dims, int max_episode_steps, uint64_t task_fingerprint);

  struct Result {
    std::optional<Episode> episode;  // set when this chunk completed one
    std::string error;               // why the chunk was refused; empty if accepted
    std::string dropped;             // why an unfinished episode was dropped, if one was
  };
  // newest_policy_version: the highest version the learner has published.
  Result Add(const gw::rl::v2::EpisodeChunk& chunk, uint64_t newest_policy_version);
  // The actor is gone (lost liveliness): its unfinished episode is discarded. True if there
  // was one.
  bool DropActor(uint32_t actor_id);

  const AssemblerCounters& counters() const { return counters_; }
  int unfinished_episodes() const;

 private:
  struct Partial {
    uint64_t episode_id = 0;
    uint64_t policy_version = 0;
    std::vector<float> desired_goal;
    std::vector<float> observation, achieved_goal, action;  // row-major, rows so far
    uint32_t steps = 0;
  };
  struct ActorStream {
    bool seen = false;
    uint64_t next_chunk_seq = 0;
    std::optional<Partial> partial;
  };
  std::string Check(const gw::rl::v2::EpisodeChunk& chunk, uint64_t newest_policy_version) const;
  Result Refuse(ActorStream* stream, std::string error);
  Episode Finish(const Partial& partial, const gw::rl::v2::EpisodeChunk& last) const;

  EpisodeDims dims_;
  int max_episode_steps_;
  uint64_t task_fingerprint_;
  std::map<uint32_t, ActorStream> streams_;
  AssemblerCounters counters_;
};

}  // namespace gw::learner
