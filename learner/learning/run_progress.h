// RunProgress: the counters of a training run that its checkpoints carry besides the learner
// (episodes, env steps, evaluation rounds, wall time, the best and the first >= 90 % round), so
// that a resumed run goes on counting where it stopped. One struct for both drivers, the
// learner process (LearnerNode) and the one-process trainer (LocalTrainer).
#pragma once

#include <cstdint>

#include "learner/learning/checkpoint.pb.h"

namespace gw::learner {

struct RunProgress {
  int64_t training_episodes = 0, evaluation_episodes = 0;
  int64_t training_env_steps = 0, evaluation_env_steps = 0;
  int64_t evaluation_rounds = 0;           // started ones, an open round included
  int64_t next_evaluation_at_episode = 0;  // training episodes
  double wall_offset_s = 0;                // wall time of the run's earlier invocations
  double best_success_rate = 0;
  double first_success_90_wall_s = -1;  // < 0: not yet
  int64_t first_success_90_env_steps = -1;

  // What a checkpoint stores at wall_s of the whole run. A round still open is redone after a
  // resume: it is not counted, and the next evaluation is due at once.
  checkpoint::Progress ToCheckpoint(bool round_open, double wall_s) const;
  // The progress of a resumed run.
  static RunProgress FromCheckpoint(const checkpoint::Progress& p);
};

}  // namespace gw::learner
