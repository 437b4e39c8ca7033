// Learner: the learning side of the system, one object, driven by one thread: it ingests
// finished episodes into the HER replay (updating the input normalisers), runs DDPG updates on
// sampled batches, and cuts a new policy version every publish_every updates. The same class
// runs in gw-train-local (episodes from threads) and in the learner process (episodes from DDS).
//
// Rate limiting: producers call AdmitInsert() before handing an episode over, so a slow learner
// throttles them and a fast learner waits for data (RateLimiter, samples_per_insert). Ingest()
// and Update() are for the learner thread only; CurrentPolicy() and counters are thread-safe.
// Determinism: the same checkpoint, then the same episodes in the same order and the same
// calls, give bit-identical networks (the sampler and normaliser RNG are part of the state).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <random>

#include "idl/config/learner.pb.h"
#include "learner/learning/ddpg.h"
#include "learner/learning/her_sampler.h"
#include "learner/learning/rate_limiter.h"
#include "learner/learning/replay_buffer.h"

namespace gw::learner {

struct LearnerCounters {
  int64_t ingested_episodes = 0;
  int64_t ingested_transitions = 0;
  int64_t rejected_episodes = 0;
  int64_t updates = 0;
  int64_t policy_version = 0;
};

class Learner {
 public:
  // action_low/high: the physical action limits the policy snapshots carry.
  Learner(const gw::config::LearnerConfig& config, const EpisodeDims& dims,
          const VectorF& action_low, const VectorF& action_high);

  const gw::config::LearnerConfig& config() const { return config_; }
  const EpisodeDims& dims() const { return dims_; }
  const VectorF& action_low() const { return action_low_; }
  const VectorF& action_high() const { return action_high_; }

  // Producers: wait until an episode of n transitions may be handed over. False on timeout or
  // after Cancel().
  bool AdmitInsert(int64_t transitions, std::chrono::milliseconds timeout);
  void Cancel();  // releases every waiter (shutdown)

  // Learner thread: validates and stores an episode; a malformed one is counted, not stored,
  // and its error returned (empty on success).
  std::string Ingest(const Episode& episode);
  // Learner thread: one update if the rate limiter allows one within `timeout`.
  std::optional<UpdateStats> Update(std::chrono::milliseconds timeout);
  bool CanUpdate() const;

  // Thread-safe: the newest published policy.
  std::shared_ptr<const PolicySnapshot> CurrentPolicy() const;
  LearnerCounters counters() const;
  int64_t replay_transitions() const { return replay_.live_transitions(); }
  double actor_learning_rate() { return ddpg_.actor_optimizer().learning_rate(); }

  // State access for checkpoints (learner thread only).
  Ddpg& ddpg() { return ddpg_; }
  ReplayBuffer& replay() { return replay_; }
  RateLimiter& rate_limiter() { return rate_limiter_; }
  std::mt19937_64& rng() { return rng_; }
  void RestoreCounters(const LearnerCounters& counters);  // republishes the policy

 private:
  void Publish();

  gw::config::LearnerConfig config_;
  EpisodeDims dims_;
  VectorF action_low_, action_high_;
  Ddpg ddpg_;
  ReplayBuffer replay_;
  HerSampler sampler_;
  RateLimiter rate_limiter_;
  std::mt19937_64 rng_;
  TransitionBatch batch_;
  mutable std::mutex mutex_;  // guards policy_ and counters_
  std::shared_ptr<const PolicySnapshot> policy_;
  LearnerCounters counters_;
};

// The goal reward a task config defines.
GoalReward GoalRewardFor(const gw::config::TaskConfig& task);
// The episode dimensions of the navigation task a config defines
// (actor_worker/task/navigation_task.h lays the observation out): observation = history x tracking
// points x 2 + action history x 2
// (+ 3 with observe_manipulator, + 1 with observe_depth), goal input 2 (image plane; 3 with
// observe_depth), goal 3 (mm), action 2.
EpisodeDims TaskEpisodeDims(const gw::config::TaskConfig& task);
// Physical action limits: +-max rotation speed (rad/s), +-max translation speed (mm/s).
void TaskActionLimits(const gw::config::TaskConfig& task, VectorF* low, VectorF* high);

}  // namespace gw::learner
