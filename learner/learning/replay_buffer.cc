#include "learner/learning/replay_buffer.h"

#include <stdexcept>
#include <string>

namespace gw::learner {

ReplayStorage EmptyReplayStorage(const EpisodeDims& dims, int64_t n) {
  if (n < 2) throw std::invalid_argument("replay capacity must be >= 2 slots");
  ReplayStorage s;
  s.dims = dims;
  s.capacity_slots = n;
  s.observations = MatrixF::Zero(dims.observation, n);
  s.achieved_goal_inputs = MatrixF::Zero(dims.goal_input, n);
  s.achieved_goals = MatrixF::Zero(dims.goal, n);
  s.actions = MatrixF::Zero(dims.action, n);
  s.goal_inputs = MatrixF::Zero(dims.goal_input, n);
  s.goals = MatrixF::Zero(dims.goal, n);
  s.episode_start.assign(n, 0);
  s.episode_transitions.assign(n, 0);
  return s;
}

ReplayBuffer::ReplayBuffer(const EpisodeDims& dims, int64_t capacity_slots)
    : dims_(dims), storage_(EmptyReplayStorage(dims, capacity_slots)) {}

void ReplayBuffer::Insert(const Episode& e) {
  const std::string error = CheckEpisode(e, dims_);
  if (!error.empty()) throw std::invalid_argument("replay: malformed episode: " + error);
  const int64_t slots = e.transitions() + 1;
  std::lock_guard<std::mutex> lock(mutex_);
  ReplayStorage& s = storage_;
  if (slots > s.capacity_slots) {
    throw std::invalid_argument("replay: episode of " + std::to_string(slots) +
                                " steps is longer than the buffer");
  }
  const auto evict_oldest = [&s] {
    const ReplayEpisodeRecord& old = s.live.front();
    for (int64_t k = old.start_slot; k <= old.start_slot + old.transitions; ++k) {
      s.episode_transitions[k] = 0;
    }
    s.live_transitions -= old.transitions;
    s.live.pop_front();
  };
  if (s.write_slot + slots > s.capacity_slots) {
    // Wrap; the tail stays unused. Episodes in the tail (at or beyond the old write position)
    // are the oldest of the ring: they go now, or slot 0 would be overwritten under a live
    // episode that is not at the front of the queue.
    while (!s.live.empty() && s.live.front().start_slot >= s.write_slot) evict_oldest();
    s.write_slot = 0;
  }
  const int64_t begin = s.write_slot, end = begin + slots;
  // Evict every live episode overlapping [begin, end): in ring order they are the oldest.
  while (!s.live.empty() && s.live.front().start_slot < end &&
         begin < s.live.front().start_slot + s.live.front().transitions + 1) {
    evict_oldest();
  }
  s.observations.middleCols(begin, slots) = e.observations;
  s.achieved_goal_inputs.middleCols(begin, slots) = e.achieved_goal_inputs;
  s.achieved_goals.middleCols(begin, slots) = e.achieved_goals;
  s.actions.middleCols(begin, slots - 1) = e.actions;
  s.actions.col(end - 1).setZero();
  s.goal_inputs.middleCols(begin, slots).colwise() = e.goal_input;
  s.goals.middleCols(begin, slots).colwise() = e.goal;
  for (int64_t k = begin; k < end; ++k) {
    s.episode_start[k] = begin;
    s.episode_transitions[k] = e.transitions();
  }
  s.live.push_back({begin, e.transitions()});
  s.live_transitions += e.transitions();
  s.write_slot = end;
  s.high_water = std::max(s.high_water, end);
  s.inserted_episodes += 1;
  s.inserted_transitions += e.transitions();
}

int64_t ReplayBuffer::live_transitions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return storage_.live_transitions;
}

int64_t ReplayBuffer::live_episodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int64_t>(storage_.live.size());
}

int64_t ReplayBuffer::inserted_transitions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return storage_.inserted_transitions;
}

void ReplayBuffer::Restore(ReplayStorage s) {
  const auto bad = [](const std::string& what) {
    return std::invalid_argument("replay checkpoint: " + what);
  };
  if (!(s.dims == dims_)) throw bad("dimensions differ from this run's task");
  if (s.capacity_slots != storage_.capacity_slots) {
    throw bad("capacity " + std::to_string(s.capacity_slots) + " differs from the config's " +
              std::to_string(storage_.capacity_slots));
  }
  const int64_t n = s.capacity_slots;
  const auto cols_ok = [n](const MatrixF& m, int rows) {
    return m.rows() == rows && m.cols() == n;
  };
  if (!cols_ok(s.observations, dims_.observation) ||
      !cols_ok(s.achieved_goal_inputs, dims_.goal_input) ||
      !cols_ok(s.achieved_goals, dims_.goal) || !cols_ok(s.actions, dims_.action) ||
      !cols_ok(s.goal_inputs, dims_.goal_input) || !cols_ok(s.goals, dims_.goal) ||
      static_cast<int64_t>(s.episode_start.size()) != n ||
      static_cast<int64_t>(s.episode_transitions.size()) != n) {
    throw bad("array sizes do not match the capacity");
  }
  if (s.write_slot < 0 || s.write_slot > n || s.high_water < 0 || s.high_water > n) {
    throw bad("write position out of range");
  }
  int64_t live = 0;
  for (const ReplayEpisodeRecord& r : s.live) {
    if (r.transitions < 1 || r.start_slot < 0 || r.start_slot + r.transitions + 1 > n) {
      throw bad("an episode record lies outside the buffer");
    }
    live += r.transitions;
  }
  if (live != s.live_transitions) throw bad("live transition count is inconsistent");
  std::lock_guard<std::mutex> lock(mutex_);
  storage_ = std::move(s);
}

}  // namespace gw::learner
