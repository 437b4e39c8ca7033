// EvaluationSchedule: when a training run evaluates its policy, and what a round found. The
// paper's schedule: after every `every_training_episodes` training episodes, `episodes`
// noise-free evaluation episodes with the newest policy; the round's success rate is known when
// the last of them has finished.
//
// Pure logic, no clock, no threads, no I/O: the caller says how many training episodes have been
// counted (started ones for the one-process trainer, which hands out the round's episodes
// itself; ingested ones for the learner process) and reports each evaluation outcome. At most
// one round is open at a time. Invariants: rounds are numbered 1, 2, ... in the order they
// open; an open round has received fewer outcomes than `episodes`; a round's next one is due
// `every_training_episodes` after the count at which it opened.
#pragma once

#include <cstdint>
#include <optional>

#include "learner/learning/episode.h"

namespace gw::learner {

struct EvaluationRound {
  int64_t round = 0;
  int64_t training_env_steps = 0;  // when the round was opened
  int64_t training_episodes = 0;
  int64_t updates = 0;  // when it finished
  double wall_s = 0;
  double success_rate = 0;
  int outcomes[kOutcomeCount] = {};
  int episodes() const;
};

class EvaluationSchedule {
 public:
  // Throws std::invalid_argument unless both are > 0.
  EvaluationSchedule(int64_t every_training_episodes, int episodes_per_round);

  // A resumed run: `rounds_started` rounds opened before (an open one included, which is redone
  // with a new number), the next due at `next_at_episode` training episodes.
  void Restore(int64_t rounds_started, int64_t next_at_episode);

  // Opens the next round if none is open and `due_count` (the caller's count of training
  // episodes) has reached the due point; the round records `training_episodes` and
  // `training_env_steps` as where it was opened. Returns the opened round, else nullptr.
  const EvaluationRound* MaybeOpen(int64_t due_count, int64_t training_episodes,
                                   int64_t training_env_steps);

  // One evaluation episode of the open round ended with `outcome`. Returns the round when this
  // was its last episode (success_rate set; updates and wall_s are the caller's to fill), and
  // closes it. Throws std::logic_error if no round is open.
  std::optional<EvaluationRound> Record(EpisodeOutcome outcome);

  bool is_open() const { return open_.has_value(); }
  const EvaluationRound& open_round() const { return *open_; }  // only while is_open()
  int64_t rounds_started() const { return rounds_started_; }
  int64_t next_at_episode() const { return next_at_episode_; }
  int episodes_per_round() const { return episodes_per_round_; }

 private:
  int64_t every_;
  int episodes_per_round_;
  int64_t rounds_started_ = 0;
  int64_t next_at_episode_;
  std::optional<EvaluationRound> open_;
};

}  // namespace gw::learner
