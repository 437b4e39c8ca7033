// A training run's history, read from its run directory (learner/run/run_directory.h) when the
// dashboard starts, so the page shows the whole run and not only what happened since:
//   metrics.csv      throughput, losses, Q, replay size, training success (one row per period)
//   evaluations.csv  evaluation success per round, over env steps and wall time
//   episodes.csv     the evaluation episodes of the newest round: Table 1 per target branch
//   config.pbtxt     how many episodes a round has (evaluation.episodes)
// Columns are found by their header names. A short last row (a process killed mid-write) is
// skipped; a missing folder or metrics.csv is an InputError naming the path.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gw::monitor {

struct MetricsPoint {
  double wall_s = 0, env_steps = 0;
  double env_steps_per_s = 0, updates_per_s = 0;
  double replay_transitions = 0, critic_loss = 0, actor_loss = 0, q_mean = 0;
  double train_success = -1;  // < 0: not known (TrainingStats does not carry it)
  double updates = 0, policy_version = 0;
};

struct EvaluationPoint {
  int64_t round = 0;
  double env_steps = 0, wall_s = 0, success = 0;
};

// One row of Table 1: a target branch's evaluation episodes by outcome.
struct BranchOutcomes {
  std::string branch;
  int episodes = 0, success = 0, wrong_branch = 0, entanglement = 0, timeout = 0, other = 0;
};

struct Table1 {
  int64_t round = 0;                     // 0: no evaluation yet
  int episodes = 0;                      // in the round so far
  int round_episodes = 0;                // a whole round has this many (0: not known)
  std::vector<BranchOutcomes> branches;  // sorted by branch name, then an "all" row
};

// Adds one episode of `branch` ending in `outcome` ("success", "wrong_branch", "entanglement",
// "timeout", anything else counts as other) to the table's branch row and its "all" row.
void CountOutcome(Table1* table, const std::string& branch, const std::string& outcome);

struct RunHistory {
  std::vector<MetricsPoint> metrics;
  std::vector<EvaluationPoint> evaluations;
  Table1 table1;
};

RunHistory LoadRunHistory(const std::filesystem::path& run_dir);

}  // namespace gw::monitor
