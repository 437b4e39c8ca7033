// TrainLocally: the whole training system in one process, built from the classes the
// distributed system runs: N GoalEnvironments on threads (what actor processes do) and one
// TrainingRun on the calling thread (what the learner process drives), joined by an in-memory
// queue instead of DDS. The Learner's rate limiter paces the environments.
//
// Evaluation follows the paper: after every `every_training_episodes` training episodes
// started, the next `episodes` episodes are noise-free evaluation episodes with the newest
// policy; a round's success rate is reported when all of them have finished.
//
// Run directory: learner/run/run_directory.h (the learner process writes the same files);
// checkpoints every checkpoint.every_s and at the end, the curve redrawn every progress period,
// a progress line logged every progress_period_s. Resuming continues from the newest
// checkpoint and appends to the CSV files.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "actor_worker/task/episode_runner.h"
#include "actor_worker/task/goal_environment.h"
#include "idl/config/learner.pb.h"
#include "learner/run/training_run.h"

namespace gw::actor {

struct LocalTrainerOptions {
  gw::config::LearnerConfig learner;
  Exploration exploration;
  int environments = 1;
  // Builds environment `index` (0..environments-1) on its thread; called once more with -1 on
  // the calling thread to learn the task's dimensions.
  std::function<std::unique_ptr<GoalEnvironment>(int index)> make_environment;
  gw::learner::VectorF action_low, action_high;  // physical limits the exported policy uses
  std::filesystem::path run_dir;
  bool resume = false;
  std::string effective_config_text;  // written to config.pbtxt
  // Stop conditions (any): wall time of this invocation, training env steps in total, an
  // evaluation round at or above a success rate, or stop_requested() (Ctrl-C).
  double max_wall_s = 1e18;
  int64_t max_env_steps = INT64_MAX;
  double stop_at_success_rate = 2.0;
  std::function<bool()> stop_requested;
  double progress_period_s = 10;
  uint64_t seed = 1;
};

using gw::learner::EvaluationRound;
using LocalTrainingResult = gw::learner::TrainingResult;

// Throws std::runtime_error on an unusable run directory or checkpoint.
LocalTrainingResult TrainLocally(const LocalTrainerOptions& options);

}  // namespace gw::actor
