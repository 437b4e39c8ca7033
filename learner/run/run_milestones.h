// RunMilestones: the figures a training run is compared by (issue 22's before/after, issue 21's
// time to success): the first evaluation round at or above each success threshold, in minutes
// of training and in training env steps, the mean of the last rounds, and the best round.
// Computed from a run dir's evaluation rounds (ReadEvaluations), in the order they were run.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "learner/run/run_directory.h"

namespace gw::learner {

struct Milestone {
  double threshold = 0;  // success rate in [0, 1]
  // The first round with success_rate >= threshold; nullopt if none reached it.
  std::optional<EvaluationPoint> first;
};

struct RunMilestones {
  int rounds = 0;
  std::vector<Milestone> milestones;  // in the order of the thresholds asked for
  // Mean success rate of the last min(last_rounds, rounds) rounds; 0 with no rounds.
  int last_rounds = 0;
  double mean_of_last = 0;
  std::optional<EvaluationPoint> best;  // the highest success, the earliest of equals
  std::optional<EvaluationPoint> last;
};

// Throws std::invalid_argument for a threshold outside [0, 1] or last_rounds < 1.
RunMilestones ComputeMilestones(const std::vector<EvaluationPoint>& rounds,
                                const std::vector<double>& thresholds, int last_rounds);

// One table, a row per run: rounds, each milestone as "MIN min / STEPS steps" ("-" if not
// reached), the mean of the last rounds, the best and the last round.
std::string MilestoneTable(const std::vector<std::string>& labels,
                           const std::vector<RunMilestones>& runs);

}  // namespace gw::learner
