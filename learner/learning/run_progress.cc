#include "learner/learning/run_progress.h"

#include <algorithm>

namespace gw::learner {

checkpoint::Progress RunProgress::ToCheckpoint(bool round_open, double wall_s) const {
  checkpoint::Progress p;
  p.set_training_episodes(training_episodes);
  p.set_evaluation_episodes(evaluation_episodes);
  p.set_training_env_steps(training_env_steps);
  p.set_evaluation_env_steps(evaluation_env_steps);
  p.set_evaluation_rounds(round_open ? evaluation_rounds - 1 : evaluation_rounds);
  p.set_next_evaluation_at_episode(round_open ? training_episodes : next_evaluation_at_episode);
  p.set_wall_s(wall_s);
  p.set_best_success_rate(best_success_rate);
  p.set_first_success_90_wall_s(first_success_90_wall_s);
  p.set_first_success_90_env_steps(first_success_90_env_steps);
  return p;
}

RunProgress RunProgress::FromCheckpoint(const checkpoint::Progress& p) {
  RunProgress r;
  r.training_episodes = p.training_episodes();
  r.evaluation_episodes = p.evaluation_episodes();
  r.training_env_steps = p.training_env_steps();
  r.evaluation_env_steps = p.evaluation_env_steps();
  r.evaluation_rounds = p.evaluation_rounds();
  r.next_evaluation_at_episode =
      std::max<int64_t>(p.next_evaluation_at_episode(), p.training_episodes());
  r.wall_offset_s = p.wall_s();
  r.best_success_rate = p.best_success_rate();
  r.first_success_90_wall_s = p.first_success_90_wall_s();
  r.first_success_90_env_steps = p.first_success_90_env_steps();
  return r;
}

}  // namespace gw::learner
