#include "deploy/monitor/dashboard/run_history.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "deploy/runtime/run_main.h"
#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"

namespace gw::monitor {

namespace {

// A CSV file of the run directory: plain cells, no quoting (the run directory writes none).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  int Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// Rows shorter than the header (a half-written last row) are left out.
bool ReadCsv(const std::filesystem::path& path, Csv* csv) {
  std::ifstream file(path);
  if (!file) return false;
  std::string line;
  if (!std::getline(file, line)) return true;
  csv->header = SplitCells(line);
  while (std::getline(file, line)) {
    auto cells = SplitCells(line);
    if (cells.size() >= csv->header.size()) csv->rows.push_back(std::move(cells));
  }
  return true;
}

double Number(const std::vector<std::string>& row, int column, double otherwise = 0) {
  if (column < 0 || column >= static_cast<int>(row.size()) || row[column].empty()) {
    return otherwise;
  }
  try {
    return std::stod(row[column]);
  } catch (const std::exception&) {
    return otherwise;
  }
}

int RoundEpisodes(const std::filesystem::path& run_dir) {
  std::ifstream file(run_dir / "config.pbtxt");
  if (!file) return 0;
  std::stringstream text;
  text << file.rdbuf();
  gw::config::LearnerConfig config;
  try {
    gw::config::ParseConfigText(text.str(), (run_dir / "config.pbtxt").string(), &config);
  } catch (const std::exception&) {
    return 0;  // a config of another role or version: the table is shown without a round size
  }
  return config.evaluation().episodes();
}

}  // namespace

void CountOutcome(Table1* table, const std::string& branch, const std::string& outcome) {
  // Indices, not references: adding the second row may move the first.
  auto index_of = [&](const std::string& name) {
    for (size_t i = 0; i < table->branches.size(); ++i) {
      if (table->branches[i].branch == name) return i;
    }
    table->branches.push_back({name});
    return table->branches.size() - 1;
  };
  const size_t rows[2] = {index_of(branch.empty() ? "?" : branch), index_of("all")};
  for (const size_t index : rows) {
    BranchOutcomes* row = &table->branches[index];
    ++row->episodes;
    if (outcome == "success") {
      ++row->success;
    } else if (outcome == "wrong_branch") {
      ++row->wrong_branch;
    } else if (outcome == "entanglement") {
      ++row->entanglement;
    } else if (outcome == "timeout") {
      ++row->timeout;
    } else {
      ++row->other;
    }
  }
  ++table->episodes;
  // Branches by name, "all" last.
  std::sort(table->branches.begin(), table->branches.end(),
            [](const BranchOutcomes& a, const BranchOutcomes& b) {
              if ((a.branch == "all") != (b.branch == "all")) return b.branch == "all";
              return a.branch < b.branch;
            });
}

RunHistory LoadRunHistory(const std::filesystem::path& run_dir) {
  if (!std::filesystem::is_directory(run_dir)) {
    throw gw::deploy::InputError("run directory " + run_dir.string() +
                                 " does not exist (give the --run-dir of a training run)");
  }
  RunHistory history;
  Csv metrics;
  if (!ReadCsv(run_dir / "metrics.csv", &metrics)) {
    throw gw::deploy::InputError(run_dir.string() +
                                 " is not a training run's directory: it has "
                                 "no metrics.csv");
  }
  const int wall = metrics.Column("wall_s"), steps = metrics.Column("training_env_steps");
  const int eps = metrics.Column("env_steps_per_s"), ups = metrics.Column("updates_per_s");
  const int replay = metrics.Column("replay_transitions"), critic = metrics.Column("critic_loss");
  const int actor = metrics.Column("actor_loss"), q = metrics.Column("q_mean");
  const int train = metrics.Column("train_success_rate_100"), updates = metrics.Column("updates");
  const int version = metrics.Column("policy_version");
  for (const auto& row : metrics.rows) {
    MetricsPoint p;
    p.wall_s = Number(row, wall);
    p.env_steps = Number(row, steps);
    p.env_steps_per_s = Number(row, eps);
    p.updates_per_s = Number(row, ups);
    p.replay_transitions = Number(row, replay);
    p.critic_loss = Number(row, critic);
    p.actor_loss = Number(row, actor);
    p.q_mean = Number(row, q);
    p.train_success = Number(row, train, -1);
    p.updates = Number(row, updates);
    p.policy_version = Number(row, version);
    history.metrics.push_back(p);
  }

  Csv evaluations;
  if (ReadCsv(run_dir / "evaluations.csv", &evaluations)) {
    const int round = evaluations.Column("round");
    const int esteps = evaluations.Column("training_env_steps");
    const int ewall = evaluations.Column("wall_s"), success = evaluations.Column("success_rate");
    for (const auto& row : evaluations.rows) {
      history.evaluations.push_back({static_cast<int64_t>(Number(row, round)), Number(row, esteps),
                                     Number(row, ewall), Number(row, success)});
    }
  }

  // Table 1 of the newest round: the run directory does not number the evaluation episodes by
  // round, so a round is taken as round_episodes consecutive rows of kind "evaluation" (the
  // learner's count; a late result of an earlier round can shift one row). The newest whole
  // round, or the first one as far as it got.
  Csv episodes;
  Table1& table = history.table1;
  table.round_episodes = RoundEpisodes(run_dir);
  if (ReadCsv(run_dir / "episodes.csv", &episodes)) {
    const int kind = episodes.Column("kind"), target = episodes.Column("target");
    const int outcome = episodes.Column("outcome");
    std::vector<const std::vector<std::string>*> evaluation_rows;
    for (const auto& row : episodes.rows) {
      if (kind >= 0 && row[kind] == "evaluation") evaluation_rows.push_back(&row);
    }
    const size_t round_size = table.round_episodes > 0 ? static_cast<size_t>(table.round_episodes)
                                                       : evaluation_rows.size();
    if (!evaluation_rows.empty()) {
      const size_t whole_rounds = evaluation_rows.size() / round_size;
      const size_t first = whole_rounds > 0 ? (whole_rounds - 1) * round_size : 0;
      const size_t end = whole_rounds > 0 ? whole_rounds * round_size : evaluation_rows.size();
      table.round = static_cast<int64_t>(std::max<size_t>(whole_rounds, 1));
      for (size_t i = first; i < end; ++i) {
        const auto& row = *evaluation_rows[i];
        CountOutcome(&table, target >= 0 ? row[target] : "?", outcome >= 0 ? row[outcome] : "");
      }
    }
  }
  return history;
}

}  // namespace gw::monitor
