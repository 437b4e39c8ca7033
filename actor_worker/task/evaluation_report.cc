#include "actor_worker/task/evaluation_report.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "learner/learning/uniform01.h"
#include "sim_core/imaging/scene_picture.h"

namespace gw::actor {

using gw::learner::Uniform01;
namespace {

using gw::learner::EpisodeOutcome;

// "85.0% (17/20)", or "-" for no episodes: one cell of the split tables.
std::string SuccessCell(int successes, int episodes) {
  if (episodes == 0) return "-";
  char text[48];
  std::snprintf(text, sizeof text, "%5.1f%% (%d/%d)", 100.0 * successes / episodes, successes,
                episodes);
  return text;
}

}  // namespace

double BranchEvaluation::mean_time_to_target_s() const {
  if (times_to_target_s.empty()) return 0;
  return std::accumulate(times_to_target_s.begin(), times_to_target_s.end(), 0.0) /
         times_to_target_s.size();
}

std::vector<int> MainBranches(const gw::sim::VesselTree& vessel) {
  std::vector<int> mains;
  const int n = static_cast<int>(vessel.branches().size());
  for (int b = 0; b < n; ++b) {
    const int parent = vessel.parent_of(b);
    if (parent < 0 || vessel.parent_of(parent) >= 0) continue;  // not a child of the root
    bool navigable = false;
    for (int d = 0; d < n; ++d) {
      navigable = navigable || (vessel.branches()[d].navigable && vessel.IsAncestorOrSelf(b, d));
    }
    if (navigable) mains.push_back(b);
  }
  return mains;
}

std::vector<EvaluationTarget> DrawEvaluationTargets(const gw::sim::VesselTree& vessel,
                                                    int targets_per_branch, uint64_t seed) {
  const std::vector<int> mains = MainBranches(vessel);
  std::mt19937_64 rng(seed);
  std::vector<EvaluationTarget> targets;
  for (size_t m = 0; m < mains.size(); ++m) {
    // Navigable branches of this subtree, weighted by centreline length.
    std::vector<int> subtree;
    std::vector<double> cumulative;
    double length = 0;
    for (int b = 0; b < static_cast<int>(vessel.branches().size()); ++b) {
      if (!vessel.branches()[b].navigable || !vessel.IsAncestorOrSelf(mains[m], b)) continue;
      subtree.push_back(b);
      length += vessel.BranchLength(b);
      cumulative.push_back(length);
    }
    for (int e = 0; e < targets_per_branch; ++e) {
      const double s = Uniform01(&rng) * length;
      size_t k = 0;
      while (k + 1 < cumulative.size() && cumulative[k] < s) ++k;
      const double before = k == 0 ? 0.0 : cumulative[k - 1];
      targets.push_back(
          {static_cast<int>(m), subtree[k], vessel.PointAlong(subtree[k], s - before)});
    }
  }
  return targets;
}

EvaluationReport EmptyReport(const gw::sim::VesselTree& vessel, int64_t policy_version) {
  EvaluationReport report;
  report.policy_version = policy_version;
  for (const int b : MainBranches(vessel)) {
    report.branches.emplace_back();
    report.branches.back().main_branch = vessel.branches()[b].name;
  }
  report.overall.main_branch = "all";
  return report;
}

void RecordEpisode(EvaluatedTrajectory trajectory, int rotation_sign_changes,
                   EvaluationReport* report) {
  if (trajectory.main_branch < 0 ||
      trajectory.main_branch >= static_cast<int>(report->branches.size()))
    throw std::invalid_argument("RecordEpisode: no main branch " +
                                std::to_string(trajectory.main_branch));
  for (BranchEvaluation* row : {&report->branches[trajectory.main_branch], &report->overall}) {
    ++row->episodes;
    ++row->outcomes[static_cast<int>(trajectory.outcome)];
    row->episode_seconds += trajectory.duration_s;
    row->rotation_sign_changes += rotation_sign_changes;
    if (trajectory.outcome == EpisodeOutcome::kSuccess) {
      row->times_to_target_s.push_back(trajectory.duration_s);
    }
  }
  report->trajectories.push_back(std::move(trajectory));
}

EvaluationReport EvaluatePolicy(NavigationTask* task, gw::learner::Policy* policy,
                                int targets_per_branch, uint64_t seed,
                                const std::function<void(int, int)>& progress) {
  const gw::sim::VesselTree& vessel = task->vessel();
  EvaluationReport report = EmptyReport(vessel, policy->version());
  const std::vector<EvaluationTarget> targets =
      DrawEvaluationTargets(vessel, targets_per_branch, seed);
  const double period_s = task->control_period_s();
  int done = 0;
  for (const EvaluationTarget& target : targets) {
    EvaluatedTrajectory trajectory;
    trajectory.main_branch = target.main_branch;
    trajectory.target_branch = target.target_branch;
    trajectory.target_mm = target.point_mm;
    int rotation_sign_changes = 0;
    int steps = 0;
    try {
      GoalStep step = task->ResetWithTarget(target.point_mm, target.target_branch);
      trajectory.tip_mm.push_back(task->frame().tip_mm);
      float last_rotation = 0;
      while (!step.done) {
        const gw::learner::VectorF& a = policy->Act(*step.observation, task->goal_input());
        if (a[0] != 0 && last_rotation != 0 && (a[0] > 0) != (last_rotation > 0)) {
          ++rotation_sign_changes;
        }
        if (a[0] != 0) last_rotation = a[0];
        step = task->Step(a);
        ++steps;
        trajectory.tip_mm.push_back(task->frame().tip_mm);
      }
    } catch (const EnvironmentError& error) {
      report.unfinished.push_back(
          {target.main_branch, target.target_branch, target.point_mm, steps, error.what()});
      if (progress) progress(++done, static_cast<int>(targets.size()));
      continue;
    }
    trajectory.outcome = task->outcome();
    trajectory.steps = task->steps();
    trajectory.duration_s = task->steps() * period_s;
    RecordEpisode(std::move(trajectory), rotation_sign_changes, &report);
    if (progress) progress(++done, static_cast<int>(targets.size()));
  }
  return report;
}

std::string FormatReportTable(const EvaluationReport& r) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-28s %8s %9s %12s %8s %8s %8s %8s %9s\n", "main branch",
                "episodes", "success", "time to tgt", "success", "wrong br", "entangl", "timeout",
                "wiggle");
  out << line;
  std::snprintf(line, sizeof line, "%-28s %8s %9s %12s %8s %8s %8s %8s %9s\n", "", "", "rate",
                "mean (s)", "count", "count", "count", "count", "(1/s)");
  out << line;
  std::vector<const BranchEvaluation*> rows;
  for (const auto& b : r.branches) rows.push_back(&b);
  rows.push_back(&r.overall);
  for (const BranchEvaluation* b : rows) {
    std::snprintf(line, sizeof line, "%-28s %8d %8.1f%% %12.1f %8d %8d %8d %8d %9.2f\n",
                  b->main_branch.c_str(), b->episodes, 100 * b->success_rate(),
                  b->mean_time_to_target_s(), b->outcomes[0], b->outcomes[1], b->outcomes[2],
                  b->outcomes[3], b->wiggle_per_s());
    out << line;
  }
  return out.str();
}

std::string FormatUnfinished(const EvaluationReport& r, const gw::sim::VesselTree& vessel) {
  if (r.unfinished.empty()) return "";
  std::ostringstream out;
  out << r.unfinished.size() << " of " << r.unfinished.size() + r.trajectories.size()
      << " episodes could not be finished and are left out of the tables:\n";
  char line[512];
  for (const UnfinishedEpisode& u : r.unfinished) {
    std::snprintf(line, sizeof line, "  %s, target at (%.1f, %.1f, %.1f) mm, after %d steps: %s\n",
                  vessel.branches()[u.target_branch].name.c_str(), u.target_mm.x(), u.target_mm.y(),
                  u.target_mm.z(), u.steps, u.reason.c_str());
    out << line;
  }
  return out.str();
}

void WriteUnfinishedCsv(const EvaluationReport& r, const gw::sim::VesselTree& vessel,
                        const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << "main_branch,target_branch,target_x_mm,target_y_mm,target_z_mm,steps,reason\n";
  for (const UnfinishedEpisode& u : r.unfinished) {
    std::string reason = u.reason;
    std::replace(reason.begin(), reason.end(), ',', ';');  // one CSV cell
    out << r.branches[u.main_branch].main_branch << "," << vessel.branches()[u.target_branch].name
        << "," << u.target_mm.x() << "," << u.target_mm.y() << "," << u.target_mm.z() << ","
        << u.steps << "," << reason << "\n";
  }
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

void WriteReportCsv(const EvaluationReport& r, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << "main_branch,episodes,success_rate,mean_time_to_target_s,success,wrong_branch,"
         "entanglement,timeout,wiggle_per_s,policy_version\n";
  std::vector<const BranchEvaluation*> rows;
  for (const auto& b : r.branches) rows.push_back(&b);
  rows.push_back(&r.overall);
  for (const BranchEvaluation* b : rows) {
    out << b->main_branch << "," << b->episodes << "," << b->success_rate() << ","
        << b->mean_time_to_target_s() << "," << b->outcomes[0] << "," << b->outcomes[1] << ","
        << b->outcomes[2] << "," << b->outcomes[3] << "," << b->wiggle_per_s() << ","
        << r.policy_version << "\n";
  }
}

std::string FormatTargetSiteTable(const EvaluationReport& r, const gw::sim::VesselTree& vessel) {
  struct Count {
    int success = 0, episodes = 0;
  };
  std::vector<Count> trunk(r.branches.size()), side(r.branches.size());
  for (const EvaluatedTrajectory& t : r.trajectories) {
    const bool on_trunk =
        vessel.branches()[t.target_branch].name == r.branches[t.main_branch].main_branch;
    Count& c = (on_trunk ? trunk : side)[t.main_branch];
    ++c.episodes;
    c.success += t.outcome == EpisodeOutcome::kSuccess;
  }
  auto cell = [](const Count& c) { return SuccessCell(c.success, c.episodes); };
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-28s %20s %20s\n", "target site", "on the main branch",
                "in a side branch");
  out << line;
  for (size_t m = 0; m < r.branches.size(); ++m) {
    std::snprintf(line, sizeof line, "%-28s %20s %20s\n", r.branches[m].main_branch.c_str(),
                  cell(trunk[m]).c_str(), cell(side[m]).c_str());
    out << line;
  }
  return out.str();
}

std::vector<bool> ProbeReachableTargets(const EvaluationReport& r,
                                        const std::vector<Eigen::Vector3d>& reached_mm,
                                        double radius_mm) {
  const double r2 = radius_mm * radius_mm;
  std::vector<bool> reachable;
  reachable.reserve(r.trajectories.size());
  for (const EvaluatedTrajectory& t : r.trajectories) {
    reachable.push_back(std::any_of(reached_mm.begin(), reached_mm.end(), [&](const auto& p) {
      return (p - t.target_mm).squaredNorm() < r2;
    }));
  }
  return reachable;
}

ReachableSplit SplitByProbeReach(const EvaluationReport& r,
                                 const std::vector<Eigen::Vector3d>& reached_mm, double radius_mm) {
  const std::vector<bool> reachable = ProbeReachableTargets(r, reached_mm, radius_mm);
  ReachableSplit split;
  split.reachable.resize(r.branches.size());
  split.unreached.resize(r.branches.size());
  for (size_t e = 0; e < r.trajectories.size(); ++e) {
    const EvaluatedTrajectory& t = r.trajectories[e];
    const bool success = t.outcome == EpisodeOutcome::kSuccess;
    SuccessCount& row = (reachable[e] ? split.reachable : split.unreached)[t.main_branch];
    SuccessCount& all = reachable[e] ? split.reachable_all : split.unreached_all;
    for (SuccessCount* c : {&row, &all}) {
      ++c->episodes;
      c->successes += success;
    }
  }
  return split;
}

namespace {

// Row m of the split: main branch m, or "all" for m == report.branches.size().
struct ReachableRow {
  const std::string& name;
  const SuccessCount &reachable, &unreached;
};
ReachableRow RowOf(const EvaluationReport& r, const ReachableSplit& split, size_t m) {
  if (m == r.branches.size()) {
    return {r.overall.main_branch, split.reachable_all, split.unreached_all};
  }
  return {r.branches[m].main_branch, split.reachable[m], split.unreached[m]};
}

}  // namespace

std::string FormatReachableTable(const EvaluationReport& r, const ReachableSplit& split) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-28s %22s %22s\n", "target", "probe-reachable",
                "not reached by probe");
  out << line;
  for (size_t m = 0; m <= r.branches.size(); ++m) {
    const ReachableRow row = RowOf(r, split, m);
    std::snprintf(line, sizeof line, "%-28s %22s %22s\n", row.name.c_str(),
                  SuccessCell(row.reachable.successes, row.reachable.episodes).c_str(),
                  SuccessCell(row.unreached.successes, row.unreached.episodes).c_str());
    out << line;
  }
  return out.str();
}

void WriteReachableCsv(const EvaluationReport& r, const ReachableSplit& split,
                       const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << "main_branch,reachable_episodes,reachable_successes,unreached_episodes,"
         "unreached_successes,policy_version\n";
  for (size_t m = 0; m <= r.branches.size(); ++m) {
    const ReachableRow row = RowOf(r, split, m);
    out << row.name << "," << row.reachable.episodes << "," << row.reachable.successes << ","
        << row.unreached.episodes << "," << row.unreached.successes << "," << r.policy_version
        << "\n";
  }
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

void WriteEpisodesCsv(const EvaluationReport& r, const gw::sim::VesselTree& vessel,
                      const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << "episode,main_branch,target_branch,target_x_mm,target_y_mm,target_z_mm,outcome,steps,"
         "duration_s,policy_version\n";
  for (size_t e = 0; e < r.trajectories.size(); ++e) {
    const EvaluatedTrajectory& t = r.trajectories[e];
    out << e << "," << r.branches[t.main_branch].main_branch << ","
        << vessel.branches()[t.target_branch].name << "," << t.target_mm.x() << ","
        << t.target_mm.y() << "," << t.target_mm.z() << "," << gw::learner::OutcomeName(t.outcome)
        << "," << t.steps << "," << t.duration_s << "," << r.policy_version << "\n";
  }
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

void DrawReportTrajectories(const EvaluationReport& r, const gw::sim::VesselTree& vessel,
                            const std::filesystem::path& png_path) {
  std::vector<gw::sim::ScenePath> paths;
  std::vector<gw::sim::SceneMarker> markers;
  for (const EvaluatedTrajectory& t : r.trajectories) {
    const bool ok = t.outcome == EpisodeOutcome::kSuccess;
    paths.push_back({t.tip_mm, ok ? cv::Scalar(60, 160, 40) : cv::Scalar(40, 40, 210), 1});
    markers.push_back({t.target_mm, ok ? cv::Scalar(30, 110, 20) : cv::Scalar(20, 20, 150)});
  }
  char title[160];
  std::snprintf(
      title, sizeof title, "tip trajectories, policy v%lld: %d episodes, %.1f %% success (green)",
      static_cast<long long>(r.policy_version), r.overall.episodes, 100 * r.overall.success_rate());
  const cv::Mat image = gw::sim::DrawScene(vessel, {}, paths, markers, title);
  if (!cv::imwrite(png_path.string(), image)) {
    throw std::runtime_error("cannot write " + png_path.string());
  }
}

}  // namespace gw::actor
