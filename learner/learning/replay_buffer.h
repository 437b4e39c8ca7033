// ReplayBuffer: whole episodes in a ring of step slots (a T-transition episode takes T + 1
// consecutive slots), oldest episodes evicted whole when the ring wraps over them, so a stored
// episode is always complete and HER can relabel with any later step of it.
//
// Invariants: every live slot belongs to exactly one live episode; an episode that is partly
// overwritten is evicted first (all its slots invalidated); live_transitions() is the sum of
// the live episodes' transition counts. Capacity is in slots (about transitions).
// Thread safety: Insert() and Read() may be called from any threads (one mutex).
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "learner/learning/episode.h"

namespace gw::learner {

struct ReplayEpisodeRecord {
  int64_t start_slot = 0;
  int32_t transitions = 0;
};

// What the sampler and the checkpoint see. Columns are slots.
struct ReplayStorage {
  EpisodeDims dims;
  int64_t capacity_slots = 0;
  MatrixF observations, achieved_goal_inputs, achieved_goals, actions;
  MatrixF goal_inputs, goals;  // the episode's desired goal, repeated per slot
  // Per slot: the first slot of its episode and the episode's transition count (0 = empty).
  std::vector<int64_t> episode_start;
  std::vector<int32_t> episode_transitions;
  int64_t write_slot = 0;                // where the next episode starts (or 0 if it does not fit)
  int64_t high_water = 0;                // slots [0, high_water) have been written at least once
  std::deque<ReplayEpisodeRecord> live;  // oldest first
  int64_t live_transitions = 0;
  int64_t inserted_episodes = 0;
  int64_t inserted_transitions = 0;
};

// An empty storage of `capacity_slots` slots: every array sized, zero, no episode.
ReplayStorage EmptyReplayStorage(const EpisodeDims& dims, int64_t capacity_slots);

class ReplayBuffer {
 public:
  ReplayBuffer(const EpisodeDims& dims, int64_t capacity_slots);

  const EpisodeDims& dims() const { return dims_; }
  // Stores a complete episode (CheckEpisode must pass; throws std::invalid_argument if not, or
  // if it is longer than the whole buffer).
  void Insert(const Episode& episode);

  int64_t live_transitions() const;
  int64_t live_episodes() const;
  int64_t inserted_transitions() const;

  // Runs f(const ReplayStorage&) under the lock.
  template <typename F>
  auto Read(F&& f) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return f(storage_);
  }
  // Replaces the whole content (checkpoint restore). Throws std::invalid_argument if the
  // dimensions or capacity differ or the storage is inconsistent.
  void Restore(ReplayStorage storage);

 private:
  EpisodeDims dims_;
  mutable std::mutex mutex_;
  ReplayStorage storage_;
};

}  // namespace gw::learner
