#include "learner/run/evaluation_schedule.h"

#include <stdexcept>
#include <string>

namespace gw::learner {

int EvaluationRound::episodes() const {
  int n = 0;
  for (int c : outcomes) n += c;
  return n;
}

EvaluationSchedule::EvaluationSchedule(int64_t every_training_episodes, int episodes_per_round)
    : every_(every_training_episodes),
      episodes_per_round_(episodes_per_round),
      next_at_episode_(every_training_episodes) {
  if (every_training_episodes <= 0 || episodes_per_round <= 0) {
    throw std::invalid_argument(
        "EvaluationSchedule: every_training_episodes and episodes must be > 0, got " +
        std::to_string(every_training_episodes) + " and " + std::to_string(episodes_per_round));
  }
}

void EvaluationSchedule::Restore(int64_t rounds_started, int64_t next_at_episode) {
  rounds_started_ = rounds_started;
  next_at_episode_ = next_at_episode;
  open_.reset();
}

const EvaluationRound* EvaluationSchedule::MaybeOpen(int64_t due_count, int64_t training_episodes,
                                                     int64_t training_env_steps) {
  if (open_ || due_count < next_at_episode_) return nullptr;
  open_.emplace();
  open_->round = ++rounds_started_;
  open_->training_episodes = training_episodes;
  open_->training_env_steps = training_env_steps;
  next_at_episode_ = due_count + every_;
  return &*open_;
}

std::optional<EvaluationRound> EvaluationSchedule::Record(EpisodeOutcome outcome) {
  if (!open_) throw std::logic_error("EvaluationSchedule::Record: no round is open");
  ++open_->outcomes[static_cast<int>(outcome)];
  if (open_->episodes() < episodes_per_round_) return std::nullopt;
  EvaluationRound done = *open_;
  done.success_rate =
      static_cast<double>(done.outcomes[static_cast<int>(EpisodeOutcome::kSuccess)]) /
      done.episodes();
  open_.reset();
  return done;
}

}  // namespace gw::learner
