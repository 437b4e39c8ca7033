// Evaluation report of a trained policy on the navigation task, like the paper's Table 1 and
// Fig. 5 (Karstensen et al., IJCARS 2022): N noise-free episodes per main branch (a child of
// the root vessel whose subtree holds navigable branches: the three hepatic veins of the liver
// model), targets drawn uniformly along the navigable centrelines of that subtree; per branch
// the success rate, time to target of the successes, outcome counts and the rotation "wiggle"
// (sign changes of the rotation command per second); the tip trajectories for a picture.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "actor_worker/task/navigation_task.h"
#include "learner/learning/policy.h"

namespace gw::actor {

struct BranchEvaluation {
  std::string main_branch;
  int episodes = 0;
  int outcomes[gw::learner::kOutcomeCount] = {};
  std::vector<double> times_to_target_s;  // successes only
  int rotation_sign_changes = 0;
  double episode_seconds = 0;

  double success_rate() const { return episodes ? double(outcomes[0]) / episodes : 0.0; }
  double wiggle_per_s() const {
    return episode_seconds > 0 ? rotation_sign_changes / episode_seconds : 0.0;
  }
  double mean_time_to_target_s() const;
};

struct EvaluatedTrajectory {
  int main_branch = -1;    // index into EvaluationReport::branches
  int target_branch = -1;  // vessel branch holding the target: the main branch or a side branch
  int steps = 0;
  double duration_s = 0;
  Eigen::Vector3d target_mm = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> tip_mm;
  gw::learner::EpisodeOutcome outcome = gw::learner::EpisodeOutcome::kTimeout;
};

// An episode the environment could not finish (EnvironmentError: the simulation did not
// converge, a bench stopped): no outcome of the policy's, so it is left out of the rates and
// listed with its reason instead, never silently dropped.
struct UnfinishedEpisode {
  int main_branch = -1;  // index into EvaluationReport::branches
  int target_branch = -1;
  Eigen::Vector3d target_mm = Eigen::Vector3d::Zero();
  int steps = 0;  // control steps taken before it failed
  std::string reason;
};

struct EvaluationReport {
  std::vector<BranchEvaluation> branches;
  BranchEvaluation overall;
  std::vector<EvaluatedTrajectory> trajectories;
  std::vector<UnfinishedEpisode> unfinished;
  int64_t policy_version = 0;
};

// The main branches of a vessel tree (see above), by branch index.
std::vector<int> MainBranches(const gw::sim::VesselTree& vessel);

// One evaluation target: a point on a navigable centreline, with its branch and main branch.
struct EvaluationTarget {
  int main_branch = -1;    // index into MainBranches(vessel) (and EvaluationReport::branches)
  int target_branch = -1;  // vessel branch holding the point
  Eigen::Vector3d point_mm = Eigen::Vector3d::Zero();
};

// targets_per_branch targets per main branch, main branch by main branch, each drawn uniformly
// along the navigable centrelines of its subtree; the same seed gives the same targets (gw-eval
// and gw-testbench evaluate on the same ones).
std::vector<EvaluationTarget> DrawEvaluationTargets(const gw::sim::VesselTree& vessel,
                                                    int targets_per_branch, uint64_t seed);

// A report with one empty row per main branch, for RecordEpisode.
EvaluationReport EmptyReport(const gw::sim::VesselTree& vessel, int64_t policy_version);
// Adds one finished episode (trajectory.main_branch names its row) to its row and to overall.
void RecordEpisode(EvaluatedTrajectory trajectory, int rotation_sign_changes,
                   EvaluationReport* report);

// Runs targets_per_branch episodes per main branch; progress(done, total) after each. An
// episode whose environment throws EnvironmentError goes to `unfinished` and the run goes on.
EvaluationReport EvaluatePolicy(NavigationTask* task, gw::learner::Policy* policy,
                                int targets_per_branch, uint64_t seed,
                                const std::function<void(int, int)>& progress = {});

std::string FormatReportTable(const EvaluationReport& report);
// "" with no unfinished episodes; else how many were left out of the table, and each with its
// target and reason.
std::string FormatUnfinished(const EvaluationReport& report, const gw::sim::VesselTree& vessel);
// The unfinished episodes as CSV rows (main branch, target branch and position, steps,
// reason; a comma in the reason becomes ';'); the header alone when there are none.
void WriteUnfinishedCsv(const EvaluationReport& report, const gw::sim::VesselTree& vessel,
                        const std::filesystem::path& path);
void WriteReportCsv(const EvaluationReport& report, const std::filesystem::path& path);
// Success per main branch split by where the target lies: on the main branch itself (the
// vein's trunk) or in one of its side branches, which need a second turn of the tip.
std::string FormatTargetSiteTable(const EvaluationReport& report,
                                  const gw::sim::VesselTree& vessel);
// Success split by whether a target is probe-reachable: within radius_mm (the task's success
// radius) of a tip position that the steering probe reached (sim_core/probes/steer_to_branch.h,
// ProbeReachedTipPoints). The paper drew its targets from the branches "reachable by hand";
// the default task keeps every navigable branch, and this split says how much of a policy's
// failure lies on targets no scripted controller with full 3-D knowledge reached either.
struct SuccessCount {
  int episodes = 0;
  int successes = 0;
};
struct ReachableSplit {
  std::vector<SuccessCount> reachable, unreached;  // per main branch (report.branches)
  SuccessCount reachable_all, unreached_all;
};
// Whether each of report.trajectories' targets is probe-reachable (strictly within radius_mm,
// as GoalReward::Reached counts success).
std::vector<bool> ProbeReachableTargets(const EvaluationReport& report,
                                        const std::vector<Eigen::Vector3d>& reached_mm,
                                        double radius_mm);
ReachableSplit SplitByProbeReach(const EvaluationReport& report,
                                 const std::vector<Eigen::Vector3d>& reached_mm, double radius_mm);
std::string FormatReachableTable(const EvaluationReport& report, const ReachableSplit& split);
// main_branch, then episodes and successes on probe-reachable and on unreached targets; the
// last row is "all".
void WriteReachableCsv(const EvaluationReport& report, const ReachableSplit& split,
                       const std::filesystem::path& path);
// One row per episode: main branch, target branch and position, outcome, steps, duration.
void WriteEpisodesCsv(const EvaluationReport& report, const gw::sim::VesselTree& vessel,
                      const std::filesystem::path& path);
// Tip trajectories over the vessel tree (frontal and lateral), green for successes, red for
// failures, targets as circles.
void DrawReportTrajectories(const EvaluationReport& report, const gw::sim::VesselTree& vessel,
                            const std::filesystem::path& png_path);

}  // namespace gw::actor
