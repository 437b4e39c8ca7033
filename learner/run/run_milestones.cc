#include "learner/run/run_milestones.h"

#include <algorithm>
#include <stdexcept>

namespace gw::learner {
namespace {

std::string Steps(double steps) {
  if (steps >= 1e6) return Format("%.2fM", steps / 1e6);
  if (steps >= 1e3) return Format("%.0fk", steps / 1e3);
  return Format("%.0f", steps);
}

std::string Percent(double rate) { return Format("%.1f %%", 100.0 * rate); }

std::string Cell(const std::optional<EvaluationPoint>& p) {
  if (!p) return "-";
  return Format("%.1f min / %s", p->wall_s / 60.0, Steps(p->training_env_steps).c_str());
}

}  // namespace

RunMilestones ComputeMilestones(const std::vector<EvaluationPoint>& rounds,
                                const std::vector<double>& thresholds, int last_rounds) {
  if (last_rounds < 1)
    throw std::invalid_argument("last_rounds must be >= 1, got " + std::to_string(last_rounds));
  RunMilestones m;
  m.rounds = static_cast<int>(rounds.size());
  for (double t : thresholds) {
    if (!(t >= 0 && t <= 1))
      throw std::invalid_argument(Format("a success threshold is in [0, 1], got %g", t));
    Milestone milestone{t, std::nullopt};
    const auto it = std::find_if(rounds.begin(), rounds.end(),
                                 [t](const EvaluationPoint& p) { return p.success_rate >= t; });
    if (it != rounds.end()) milestone.first = *it;
    m.milestones.push_back(milestone);
  }
  m.last_rounds = std::min(last_rounds, m.rounds);
  if (m.rounds > 0) {
    double sum = 0;
    for (auto it = rounds.end() - m.last_rounds; it != rounds.end(); ++it) sum += it->success_rate;
    m.mean_of_last = sum / m.last_rounds;
    // max_element returns the first of equal maxima: the earliest best round.
    m.best = *std::max_element(rounds.begin(), rounds.end(),
                               [](const EvaluationPoint& a, const EvaluationPoint& b) {
                                 return a.success_rate < b.success_rate;
                               });
    m.last = rounds.back();
  }
  return m;
}

std::string MilestoneTable(const std::vector<std::string>& labels,
                           const std::vector<RunMilestones>& runs) {
  if (labels.size() != runs.size())
    throw std::invalid_argument("MilestoneTable: one label per run");
  std::string out = "| run | rounds |";
  std::string rule = "|---|---|";
  if (!runs.empty()) {
    for (const Milestone& m : runs.front().milestones) {
      out += Format(" first >= %.0f %% |", 100.0 * m.threshold);
      rule += "---|";
    }
  }
  out += " mean of last rounds | best | last |\n" + rule + "---|---|---|\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunMilestones& r = runs[i];
    out += "| " + labels[i] + " | " + std::to_string(r.rounds) + " |";
    for (const Milestone& m : r.milestones) out += " " + Cell(m.first) + " |";
    out += r.rounds == 0
               ? std::string(" - | - | - |")
               : Format(" %s (%d) | %s at %s | %s at %s |", Percent(r.mean_of_last).c_str(),
                        r.last_rounds, Percent(r.best->success_rate).c_str(), Cell(r.best).c_str(),
                        Percent(r.last->success_rate).c_str(), Cell(r.last).c_str());
    out += "\n";
  }
  return out;
}

}  // namespace gw::learner
