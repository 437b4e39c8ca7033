// LearnerNode: the learner process: a TrainingRun (learner/run/training_run.h) fed over DDS
// instead of from threads.
//
//  - EpisodeChunks from every actor are reassembled and checked by EpisodeAssembler; a refused
//    chunk or a dropped episode is counted (TrainingStats.chunks_rejected / episodes_dropped)
//    and logged, never inserted in part. Finished episodes wait for the rate limiter; while
//    many are waiting, the learner closes gw/rl/IngestGate and the actors start no training
//    episode until it opens (IngestGateRule), so that the learner keeps taking every chunk
//    and the CPU the actors would spend goes to training. Actors that ignore the gate are held
//    back by DDS (their reliable writers block once the learner stops taking).
//  - Actors are known by their ActorStatus heartbeats; one silent for actor_lost_after_s is
//    lost: its unfinished episode is discarded and its share of an evaluation round goes to
//    the others.
//  - Every publish_weights_every_updates a new PolicyWeights version is published
//    (transient-local, keep-last 1: a late or restarted actor gets the newest at once). After a
//    resume, versions continue above every version an actor reports, so they never repeat.
//  - Evaluation as in the paper: after every `every_training_episodes` training episodes,
//    `episodes` noise-free episodes are spread over the live actors (ActorControl EVALUATE);
//    the round's EvalResults (of its round number and at least the policy version it opened
//    with) give the success rate.
//  - TrainingStats every stats_period_s; run directory as gw-train-local writes it
//    (run_directory.h); checkpoints every checkpoint.every_s and at the stop (SIGTERM/SIGINT).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "idl/config/learner.pb.h"
#include "learner/run/training_run.h"

namespace gw::learner {

struct LearnerNodeOptions {
  gw::config::LearnerConfig config;  // dds.domain_id and transport_profile already applied
  std::filesystem::path run_dir;
  bool resume = false;
  std::string effective_config_text;
  double max_wall_s = 1e18;           // of this invocation
  double stop_at_success_rate = 2.0;  // an evaluation round at or above it ends the run
  std::function<bool()> stop_requested;
  double progress_period_s = 10;
  double actor_lost_after_s = 3;  // the ActorStatus liveliness lease
};

using LearnerNodeResult = TrainingResult;

// Runs until a stop condition; writes a final checkpoint. Throws std::runtime_error (DDS,
// run directory, checkpoint) on what it cannot recover from.
LearnerNodeResult RunLearnerNode(const LearnerNodeOptions& options);

}  // namespace gw::learner
