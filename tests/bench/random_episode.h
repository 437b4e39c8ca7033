// A synthetic episode of the given dimensions for the learner benchmarks: uniform values in
// [-1, 1], achieved goals and the goal scaled to +-50 mm (so few relabelled goals are reached).
#pragma once

#include "learner/learning/episode.h"

namespace gw::bench {

inline gw::learner::Episode RandomEpisode(const gw::learner::EpisodeDims& d, int transitions) {
  using gw::learner::MatrixF;
  using gw::learner::VectorF;
  gw::learner::Episode e;
  e.observations = MatrixF::Random(d.observation, transitions + 1);
  e.achieved_goal_inputs = MatrixF::Random(d.goal_input, transitions + 1);
  e.achieved_goals = MatrixF::Random(d.goal, transitions + 1) * 50;
  e.actions = MatrixF::Random(d.action, transitions);
  e.goal_input = VectorF::Random(d.goal_input);
  e.goal = VectorF::Random(d.goal) * 50;
  return e;
}

}  // namespace gw::bench
