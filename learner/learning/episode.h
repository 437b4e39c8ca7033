// Episode: one finished goal-conditioned episode as the learner stores it. The learner knows no
// physics: an episode is T transitions of fixed-width float vectors.
//
// Per step t = 0..T: the observation o_t, and the goal the step achieved, twice: as the network
// sees it (achieved_goal_input, e.g. the tip projected to the image and normalised) and as the
// reward is computed from it (achieved_goal, e.g. the tip in 3-D, mm). Per transition t = 0..T-1
// the action a_t (normalised to [-1, 1]). The desired goal, again in both forms, is fixed for
// the episode. Keeping the reward form lets HER recompute rewards exactly as the task does.
#pragma once

#include <cstdint>
#include <string>

#include "learner/learning/mlp.h"

namespace gw::learner {

// The classes of a finished episode; gw::rl::v2::EpisodeOutcome (idl/wire/gw_rl.idl) carries the
// same four on the wire, plus OUTCOME_NONE (still running) and OUTCOME_SIM_ERROR, offset by one.
enum class EpisodeOutcome : int32_t {
  kSuccess = 0,
  kWrongBranch = 1,
  kEntanglement = 2,
  kTimeout = 3,
};
const char* OutcomeName(EpisodeOutcome outcome);
inline constexpr int kOutcomeCount = 4;

struct EpisodeDims {
  int observation = 0;
  int goal_input = 0;  // what the networks see of a goal
  int goal = 0;        // what the reward is computed from
  int action = 0;
  bool operator==(const EpisodeDims&) const = default;
};

struct Episode {
  // Columns are steps: observations (observation x T+1), achieved_goal_inputs
  // (goal_input x T+1), achieved_goals (goal x T+1), actions (action x T).
  MatrixF observations, achieved_goal_inputs, achieved_goals, actions;
  VectorF goal_input, goal;
  EpisodeOutcome outcome = EpisodeOutcome::kTimeout;
  int64_t policy_version = 0;
  bool evaluation = false;
  std::string target_label;  // e.g. the target's branch, for per-branch reports
  // Where it came from, for the run's records (episodes.csv): the actor and the actor's episode
  // id, which is unique over the actor's restarts; -1 for the episodes of a local trainer.
  int64_t source_actor = -1, source_episode = -1;

  int transitions() const { return static_cast<int>(actions.cols()); }
};

// Empty string if the episode is well formed for `dims`, else what is wrong: column counts,
// widths, non-finite values, actions outside [-1, 1], no transition.
std::string CheckEpisode(const Episode& episode, const EpisodeDims& dims);

}  // namespace gw::learner
