// ActorNode: the actor_worker process (docs/architecture.md, section 2): one environment (a
// simulator instance and the task), the actor network, and DDS.
//
//  - Weights: every PolicyWeights sample that arrives and passes its checks (CRC, layout,
//    dimensions) replaces the policy at once; episodes never wait for new weights, and the
//    status reports how many versions behind the learner's newest (TrainingStats) the actor is.
//    Before the first weights it acts at random.
//  - Training episodes are split into EpisodeChunks and written; while no learner is matched,
//    finished episodes are kept, at most max_buffered_episodes (the oldest dropped), and the
//    actor stops producing more until one is. A chunk a blocked writer could not deliver is
//    retried, never sent twice; an episode whose learner vanished mid-send is dropped.
//  - Intake: no training episode starts while the learner's gw/rl/IngestGate is closed (it
//    holds more episodes than its rate limiter lets in soon); the episode under way is
//    finished and sent, evaluation episodes and commands go on.
//  - Heartbeat: ActorStatus every status_period_s from a thread of its own, so the liveliness
//    lease holds through long episodes and blocked writes.
//  - ActorControl (its own actor_id, each command_seq once): PAUSE, RESUME, STOP, SET_NOISE,
//    EVALUATE (n noise-free episodes for a round, each reported as an EvalResult).
//  - A simulator failure discards the episode (counted) and the actor goes on.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "actor_worker/task/navigation_task.h"
#include "idl/config/actor_worker.pb.h"

namespace gw::actor {

struct ActorNodeOptions {
  gw::config::ActorWorkerConfig config;  // dds overrides already applied
  uint32_t actor_id = 0;
  std::function<bool()> stop_requested;
  // Stops after this many training episodes were handed to DDS (tests, benchmarks); < 0: never.
  int64_t max_training_episodes = -1;
  // Nice value of the simulation thread only (Linux nice is per thread): a cluster of more
  // simulators than cores lowers them so the learner, and this process's own DDS and heartbeat
  // threads, are scheduled first.
  int simulation_nice = 0;
};

struct ActorNodeResult {
  int64_t training_episodes = 0, evaluation_episodes = 0, env_steps = 0;
  int64_t episodes_dropped_unsent = 0, failed_episodes = 0, weights_refused = 0;
};

// The two seeds of actor `actor_id` whose config has `seed: config_seed` (0: from the id alone):
// its environment's (targets, simulated delays) and its exploration noise's. Each actor of a
// cluster gets its own of both, also when they all run one config with a seed set; with
// config_seed 0 they are what they always were, so default runs keep their streams.
uint64_t ActorTaskSeed(uint64_t config_seed, uint32_t actor_id);
uint64_t ActorExplorationSeed(uint64_t config_seed, uint32_t actor_id);

// `task` is the environment the actor drives (MakeSimNavigationTask for the simulator).
ActorNodeResult RunActorNode(const ActorNodeOptions& options, std::unique_ptr<NavigationTask> task);

}  // namespace gw::actor
