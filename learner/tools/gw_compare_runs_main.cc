// gw-compare-runs: the evaluation success curves of several run directories on one plot (PNG),
// over wall time or over training env steps, e.g. the one-process and the distributed run.
//
//   gw-compare-runs --out compare.png [--x wall|steps] RUN_DIR[=LABEL] ...
// Exit codes: 0 written, 1 a run dir without evaluations.csv, 2 usage.
#include <iostream>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/run_main.h"
#include "learner/run/learning_curve.h"
#include "learner/run/run_directory.h"

namespace {

constexpr int kColours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b};

gw::learner::CurveSeries Load(const std::string& spec, bool wall, int colour) {
  const size_t eq = spec.find('=');
  const std::string dir = spec.substr(0, eq);
  gw::learner::CurveSeries s{eq == std::string::npos ? dir : spec.substr(eq + 1), {}, {}, colour};
  for (const gw::learner::EvaluationPoint& p : gw::learner::ReadEvaluations(dir, false)) {
    s.x.push_back(wall ? p.wall_s / 60.0 : p.training_env_steps);
    s.y.push_back(p.success_rate);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-compare-runs",
                              "Evaluation success of several runs on one plot (PNG).");
  cli.AddFlag("out", "PNG", "the picture to write", "");
  cli.AddFlag("x", "AXIS", "wall (minutes of training) or steps (training env steps)", "wall");
  cli.AllowPositional("RUN_DIR", "run folders, each optionally RUN_DIR=LABEL to name its curve");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    if (!cli.IsSet("out")) throw gw::deploy::UsageError("--out is required");
    if (cli.positional().empty()) throw gw::deploy::UsageError("name at least one run dir");
    const std::string x = cli.Get("x");
    if (x != "wall" && x != "steps")
      throw gw::deploy::UsageError("--x is wall or steps, got '" + x + "'");
    std::vector<gw::learner::CurveSeries> series;
    for (const std::string& spec : cli.positional()) {
      series.push_back(Load(spec, x == "wall", kColours[series.size() % std::size(kColours)]));
    }
    gw::learner::DrawLearningCurve(
        series,
        {"evaluation success rate", x == "wall" ? "minutes of training" : "training env steps",
         "success rate", 0, 1, 0.9},
        cli.Get("out"));
    return 0;
  });
}
