#include "actor_worker/testbench/bench_report.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace gw::actor {

using gw::learner::EpisodeOutcome;
using gw::learner::OutcomeName;

void JudgeAgainstTruth(const std::map<uint64_t, TwinTruthRow>& truth,
                       const gw::sim::VesselTree& vessel, double success_radius_mm,
                       std::vector<BenchEpisodeRow>* rows) {
  if (truth.empty()) return;
  for (BenchEpisodeRow& row : *rows) {
    const auto& steps = row.result.steps;
    if (steps.empty()) continue;
    const uint64_t first = steps.front().frame_seq, last = steps.back().frame_seq;
    row.true_outcome =
        TrueOutcome(truth, vessel, row.result.trajectory, first, last, success_radius_mm);
    if (const auto it = truth.find(last); it != truth.end()) row.true_last = it->second;
  }
}

EvaluationReport BenchReport(const std::vector<BenchEpisodeRow>& rows,
                             const gw::sim::VesselTree& vessel) {
  int64_t version = -1;
  for (const BenchEpisodeRow& row : rows) version = std::max(version, row.result.policy_version);
  EvaluationReport report = EmptyReport(vessel, version);
  for (const BenchEpisodeRow& row : rows) {
    if (!row.result.error.empty()) continue;
    RecordEpisode(row.result.trajectory, row.result.rotation_sign_changes, &report);
  }
  return report;
}

void WriteBenchEpisodesCsv(const std::vector<BenchEpisodeRow>& rows,
                           const gw::sim::VesselTree& vessel, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << "episode,main_branch,target_branch,target_x_mm,target_y_mm,target_z_mm,outcome,steps,"
         "duration_s,policy_version,policy,bench_error,first_frame_seq,last_frame_seq,tip_x_mm,"
         "tip_y_mm,tip_z_mm,tip_branch,true_outcome,true_tip_x_mm,true_tip_y_mm,true_tip_z_mm,"
         "true_tip_branch,tracker_tip_error_mm\n";
  const std::vector<int> mains = MainBranches(vessel);
  // Commas and line breaks in free text would break the columns.
  auto clean = [](std::string text) {
    for (char& c : text)
      if (c == ',' || c == '\n' || c == '\r') c = ';';
    return text;
  };
  for (size_t e = 0; e < rows.size(); ++e) {
    const BenchEpisodeResult& r = rows[e].result;
    const EvaluatedTrajectory& t = r.trajectory;
    char numbers[256];
    out << e << "," << vessel.branches()[mains[t.main_branch]].name << ","
        << vessel.branches()[t.target_branch].name << "," << t.target_mm.x() << ","
        << t.target_mm.y() << "," << t.target_mm.z() << ","
        << (r.error.empty() ? OutcomeName(t.outcome) : "bench_error") << "," << t.steps << ","
        << t.duration_s << "," << r.policy_version << "," << clean(r.policy) << ","
        << clean(r.error) << ",";
    if (r.steps.empty()) {
      out << ",,,,,,";
    } else {
      const BenchStepRecord& last = r.steps.back();
      std::snprintf(numbers, sizeof numbers, "%llu,%llu,%.3f,%.3f,%.3f,",
                    static_cast<unsigned long long>(r.steps.front().frame_seq),
                    static_cast<unsigned long long>(last.frame_seq), last.tip_world_mm.x(),
                    last.tip_world_mm.y(), last.tip_world_mm.z());
      out << numbers << last.tip_branch << ",";
    }
    if (rows[e].true_outcome && rows[e].true_last && !r.steps.empty()) {
      const TwinTruthRow& truth = *rows[e].true_last;
      std::snprintf(numbers, sizeof numbers, "%.3f,%.3f,%.3f,", truth.tip_mm.x(), truth.tip_mm.y(),
                    truth.tip_mm.z());
      out << OutcomeName(*rows[e].true_outcome) << "," << numbers << truth.tip_branch << ","
          << (truth.tip_mm - r.steps.back().tip_world_mm).norm() << "\n";
    } else {
      out << ",,,,,\n";
    }
  }
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

std::string FormatTruthTable(const std::vector<BenchEpisodeRow>& rows) {
  int counts[gw::learner::kOutcomeCount + 1][gw::learner::kOutcomeCount] = {};
  int judged = 0, agree = 0;
  for (const BenchEpisodeRow& row : rows) {
    if (!row.true_outcome) continue;
    const int bench = row.result.error.empty() ? static_cast<int>(row.result.trajectory.outcome)
                                               : gw::learner::kOutcomeCount;
    const int truth = static_cast<int>(*row.true_outcome);
    ++counts[bench][truth];
    ++judged;
    agree += bench == truth;
  }
  if (judged == 0) return "";
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-22s", "bench verdict \\ truth");
  out << line;
  for (int k = 0; k < gw::learner::kOutcomeCount; ++k) {
    std::snprintf(line, sizeof line, " %13s", OutcomeName(static_cast<EpisodeOutcome>(k)));
    out << line;
  }
  out << "\n";
  for (int b = 0; b <= gw::learner::kOutcomeCount; ++b) {
    std::snprintf(line, sizeof line, "%-22s",
                  b < gw::learner::kOutcomeCount ? OutcomeName(static_cast<EpisodeOutcome>(b))
                                                 : "bench_error");
    out << line;
    for (int k = 0; k < gw::learner::kOutcomeCount; ++k) {
      std::snprintf(line, sizeof line, " %13d", counts[b][k]);
      out << line;
    }
    out << "\n";
  }
  std::snprintf(line, sizeof line, "the bench's verdict is the truth's in %d of %d episodes\n",
                agree, judged);
  out << line;
  return out.str();
}

}  // namespace gw::actor
