// The testbench's run directory, in gw-eval's layout and more (README, "Ex vivo and the digital
// twin"): eval/evaluation.csv (Table 1 per main branch, gw-eval's columns), eval/episodes.csv
// (gw-eval's columns first, then the bench's own: the policy, why the bench ended an episode, the
// frames, the bench's final tip, and, with a twin, the truth), eval/steps.csv (every step's
// tracking and command), eval/trajectories.png, and eval/report.txt (the tables as printed).
//
// The truth: with the twin's records, each episode's outcome by the simulator's own tip, branch
// and entanglement signal (twin_record.h) beside the bench's verdict, and the tracker's tip
// error at the last frame; the agreement table counts bench verdict x true outcome.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "actor_worker/testbench/bench_session.h"
#include "actor_worker/testbench/twin_record.h"

namespace gw::actor {

struct BenchEpisodeRow {
  BenchEpisodeResult result;
  std::optional<gw::learner::EpisodeOutcome> true_outcome;  // with a twin
  std::optional<TwinTruthRow> true_last;                    // the truth at the last frame
};

// Fills true_outcome / true_last of every row from the twin's truth (no-op when empty).
void JudgeAgainstTruth(const std::map<uint64_t, TwinTruthRow>& truth,
                       const gw::sim::VesselTree& vessel, double success_radius_mm,
                       std::vector<BenchEpisodeRow>* rows);

// The rows the bench finished, as gw-eval's report (aborted episodes are not in it).
EvaluationReport BenchReport(const std::vector<BenchEpisodeRow>& rows,
                             const gw::sim::VesselTree& vessel);

void WriteBenchEpisodesCsv(const std::vector<BenchEpisodeRow>& rows,
                           const gw::sim::VesselTree& vessel, const std::filesystem::path& path);

// "bench verdict x truth" counts, and how many episodes the bench ended itself; empty without
// truth.
std::string FormatTruthTable(const std::vector<BenchEpisodeRow>& rows);

}  // namespace gw::actor
