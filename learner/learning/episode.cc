#include "learner/learning/episode.h"

#include <cmath>

namespace gw::learner {

const char* OutcomeName(EpisodeOutcome outcome) {
  switch (outcome) {
    case EpisodeOutcome::kSuccess:
      return "success";
    case EpisodeOutcome::kWrongBranch:
      return "wrong_branch";
    case EpisodeOutcome::kEntanglement:
      return "entanglement";
    case EpisodeOutcome::kTimeout:
      return "timeout";
  }
  return "unknown";
}

namespace {
std::string Shape(const MatrixF& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}
}  // namespace

std::string CheckEpisode(const Episode& e, const EpisodeDims& d) {
  const int t = e.transitions();
  if (t < 1) return "episode has no transition";
  const auto expect = [&](const MatrixF& m, int rows, int cols, const char* what) -> std::string {
    if (m.rows() != rows || m.cols() != cols) {
      return std::string(what) + " is " + Shape(m) + ", expected " + std::to_string(rows) + "x" +
             std::to_string(cols);
    }
    if (!m.allFinite()) return std::string(what) + " holds a non-finite value";
    return "";
  };
  for (const std::string& err :
       {expect(e.observations, d.observation, t + 1, "observations"),
        expect(e.achieved_goal_inputs, d.goal_input, t + 1, "achieved_goal_inputs"),
        expect(e.achieved_goals, d.goal, t + 1, "achieved_goals"),
        expect(e.actions, d.action, t, "actions"),
        expect(e.goal_input, d.goal_input, 1, "goal_input"), expect(e.goal, d.goal, 1, "goal")}) {
    if (!err.empty()) return err;
  }
  if (e.actions.cwiseAbs().maxCoeff() > 1.0f + 1e-6f) return "an action lies outside [-1, 1]";
  const int outcome = static_cast<int>(e.outcome);
  if (outcome < 0 || outcome >= kOutcomeCount) return "unknown outcome " + std::to_string(outcome);
  return "";
}

}  // namespace gw::learner
