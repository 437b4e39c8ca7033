// gw-compare-runs: the evaluation rounds of several run directories side by side: a table of
// milestones on stdout (the first round at >= 50 / 70 / 80 / 90 % success, in minutes of
// training and training env steps, the mean of the last rounds, the best and the last round),
// and with --out their success curves on one plot (PNG), over wall time or training env steps.
//
//   gw-compare-runs [--out compare.png] [--x wall|steps] [--last-rounds N] RUN_DIR[=LABEL] ...
// Exit codes: 0 done, 1 a run dir without a readable evaluations.csv, 2 usage.
#include <iostream>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/run_main.h"
#include "learner/run/learning_curve.h"
#include "learner/run/run_directory.h"
#include "learner/run/run_milestones.h"

namespace {

constexpr int kColours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b};

struct Run {
  std::string label;
  std::vector<gw::learner::EvaluationPoint> rounds;
};

Run Load(const std::string& spec) {
  const size_t eq = spec.find('=');
  const std::string dir = spec.substr(0, eq);
  return {eq == std::string::npos ? dir : spec.substr(eq + 1),
          gw::learner::ReadEvaluations(dir, false)};
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-compare-runs",
                              "Evaluation rounds of several runs: a milestone table, a plot.");
  cli.AddFlag("out", "PNG", "also draw the success curves into this picture", "");
  cli.AddFlag("x", "AXIS", "the plot's x: wall (minutes of training) or steps (env steps)", "wall");
  cli.AddFlag("last-rounds", "N", "the table's mean is over each run's last N rounds", "10");
  cli.AllowPositional("RUN_DIR", "run folders, each optionally RUN_DIR=LABEL to name it");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    if (cli.positional().empty()) throw gw::deploy::UsageError("name at least one run dir");
    const std::string x = cli.Get("x");
    if (x != "wall" && x != "steps")
      throw gw::deploy::UsageError("--x is wall or steps, got '" + x + "'");
    const int last_rounds = static_cast<int>(cli.GetInt("last-rounds", 1, 1000000));
    std::vector<Run> runs;
    for (const std::string& spec : cli.positional()) runs.push_back(Load(spec));

    std::vector<std::string> labels;
    std::vector<gw::learner::RunMilestones> milestones;
    for (const Run& run : runs) {
      labels.push_back(run.label);
      milestones.push_back(
          gw::learner::ComputeMilestones(run.rounds, {0.5, 0.7, 0.8, 0.9}, last_rounds));
    }
    std::cout << gw::learner::MilestoneTable(labels, milestones);

    if (cli.IsSet("out")) {
      std::vector<gw::learner::CurveSeries> series;
      for (const Run& run : runs) {
        gw::learner::CurveSeries s{
            run.label, {}, {}, kColours[series.size() % std::size(kColours)]};
        for (const gw::learner::EvaluationPoint& p : run.rounds) {
          s.x.push_back(x == "wall" ? p.wall_s / 60.0 : p.training_env_steps);
          s.y.push_back(p.success_rate);
        }
        series.push_back(std::move(s));
      }
      gw::learner::DrawLearningCurve(
          series,
          {"evaluation success rate", x == "wall" ? "minutes of training" : "training env steps",
           "success rate", 0, 1, 0.9},
          cli.Get("out"));
    }
    return 0;
  });
}
