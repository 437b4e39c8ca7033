// gw-sim: runs the guidewire simulator from the command line.
//
//   gw-sim run --vessel porcine_liver_v1|porcine_liver_v2|aortic_route_v1|FILE.json
//              --wire radifocus_m|steve_parity|FILE.pbtxt
//              --actions FILE.csv|random|wiggle --steps N --seed S --out DIR [--video]
//   gw-sim sweep --vessel ... --wire ... [--angle-step-deg 15] [--push-mm 60] --out DIR
//   gw-sim reach --vessel ... --wire ... [--branch NAME] [--max-steps 600] --out DIR
//   gw-sim export-vessel --vessel porcine_liver_v2 --out FILE.json
//
// `run` writes DIR/steps.csv (one row per control step), DIR/wire.png (the vessel tree with
// the final wire and the tip's path, frontal and lateral) and with --video DIR/fluoro.avi
// (synthetic fluoroscopy, 7.5 frames/s). Action CSV: header rotation_rad_s,translation_mm_s,
// one row per control step. `sweep` turns the base at the insertion to each angle in turn and
// pushes straight on (DIR/sweep.csv, DIR/sweep.png): which base angle leads into which branch,
// and how far a plain push gets. `reach` steers the tip into each navigable branch with a
// controller that knows the 3-D shape (sim_core/probes/steer_to_branch.h; DIR/reach.csv,
// DIR/reach.png): how deep each branch can be reached, and the share of targets within the success
// radius of a tip position it reached: lower bounds. Exit codes: 0 done, 1 simulation or file
// error, 2 usage error.
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <sstream>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "idl/config/actor_worker.pb.h"
#include "sim_core/anatomy/built_in_vessels.h"
#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/control/action_csv.h"
#include "sim_core/imaging/field_of_view.h"
#include "sim_core/imaging/fluoroscopy.h"
#include "sim_core/imaging/scene_picture.h"
#include "sim_core/physics/sim_config.h"
#include "sim_core/physics/simulator.h"
#include "sim_core/physics/wire_model.h"
#include "sim_core/probes/steer_to_branch.h"
#include "sim_core/probes/turn_then_push.h"

namespace {

using gw::deploy::UsageError;
using gw::sim::Action;

class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

gw::config::WireConfig ReadWire(const std::string& name_or_path) {
  if (name_or_path == "radifocus_m" || name_or_path == "steve_parity") {
    return gw::sim::WirePreset(name_or_path);
  }
  if (!std::filesystem::is_regular_file(name_or_path)) {
    throw FileError("--wire '" + name_or_path +
                    "' is neither a built-in wire (radifocus_m, "
                    "steve_parity) nor a readable WireConfig text file");
  }
  gw::config::WireConfig wire;
  gw::config::LoadConfigFile(name_or_path, &wire);
  return wire;
}

// An output file of a command, opened for writing; a folder or file that cannot be written is
// an error naming it.
std::ofstream CreateOutput(const std::filesystem::path& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  std::ofstream file(dir / name);
  if (!file) throw FileError((dir / name).string() + ": cannot write");
  return file;
}

void WritePicture(const std::filesystem::path& dir, const std::string& name,
                  const cv::Mat& picture) {
  if (!cv::imwrite((dir / name).string(), picture)) {
    throw FileError((dir / name).string() + ": cannot write");
  }
}

// What the commands simulate: the actor config's task and sim blocks, with --wire.
struct Setup {
  gw::config::ActorWorkerConfig actor;
  gw::config::SimConfig sim;
  double period_s = 0;
  gw::sim::ActionLimits limits;
  std::string vessel;  // --vessel, else the config's task.vessel
};

Setup ReadSetup(const gw::deploy::CommandLine& cli) {
  Setup setup;
  gw::config::LoadConfigFile(cli.Get("config"), &setup.actor);
  setup.sim = setup.actor.sim();
  *setup.sim.mutable_wire() = ReadWire(cli.Get("wire"));
  gw::config::ConfigChecker checker(cli.Get("config"), setup.sim, nullptr);
  gw::config::CheckBounds(setup.sim, checker);
  gw::sim::CheckSimConfig(setup.sim, "sim.", checker);
  if (!checker.problems().empty()) throw gw::config::ConfigError(checker.problems());
  setup.period_s = 1.0 / setup.actor.task().control_frequency_hz();
  setup.limits = {setup.actor.task().max_rotation_speed_rad_s(),
                  setup.actor.task().max_translation_speed_mm_s()};
  setup.vessel = cli.IsSet("vessel") ? cli.Get("vessel") : setup.actor.task().vessel();
  return setup;
}

int Run(const gw::deploy::CommandLine& cli) {
  const Setup setup = ReadSetup(cli);
  const gw::config::ActorWorkerConfig& actor = setup.actor;
  const gw::config::SimConfig& sim_config = setup.sim;
  const gw::sim::ActionLimits& limits = setup.limits;
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel(setup.vessel);
  gw::sim::Simulator sim(sim_config, vessel, setup.period_s, limits);

  const std::string source = cli.Get("actions");
  std::vector<Action> script;
  if (source != "random" && source != "wiggle") script = gw::sim::ReadActionCsv(source);
  int steps = static_cast<int>(cli.GetInt("steps", 1, 10000000));
  if (!script.empty() && (!cli.IsSet("steps") || steps > static_cast<int>(script.size()))) {
    steps = static_cast<int>(script.size());
  }
  std::mt19937_64 rng(static_cast<uint64_t>(cli.GetInt("seed", 0, INT64_MAX)));
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  auto next_action = [&](int k) {
    if (source == "random") {
      return Action{uniform(-limits.max_rotation_rad_s, limits.max_rotation_rad_s),
                    uniform(-0.5, 1.0) * limits.max_translation_mm_s};
    }
    if (source == "wiggle") {  // the paper's rotate-back-and-forth while pushing
      return Action{(k / 4) % 2 ? limits.max_rotation_rad_s : -limits.max_rotation_rad_s,
                    0.5 * limits.max_translation_mm_s};
    }
    return script[k];
  };

  const std::filesystem::path out = cli.Get("out");
  std::ofstream csv = CreateOutput(out, "steps.csv");
  csv << "step,t_s,inserted_mm,rotation_rad,tip_x_mm,tip_y_mm,tip_z_mm,tip_branch,"
         "max_contact_n,entangled\n";
  cv::VideoWriter video;
  std::unique_ptr<gw::sim::FluoroscopyRenderer> renderer;
  if (cli.GetSwitch("video")) {
    // A tool for looking: it draws what it can, and says what the frames miss.
    for (const std::string& problem :
         gw::sim::CheckFieldOfView(sim.carm(), vessel, gw::sim::kTaskViewMarginMm)
             .Problems("sim.imaging"))
      spdlog::warn("{}", problem);
    const auto& g = sim.carm().geometry();
    video.open((out / "fluoro.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
               actor.task().control_frequency_hz(), cv::Size(g.width_px, g.height_px), false);
    if (!video.isOpened()) throw FileError((out / "fluoro.avi").string() + ": cannot write");
    renderer = std::make_unique<gw::sim::FluoroscopyRenderer>(vessel, sim.carm(),
                                                              gw::sim::FluoroscopyOptions{});
  }

  std::vector<Eigen::Vector3d> tip_path = {sim.output().tip_mm};
  int status = 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  cv::Mat frame;
  for (int k = 0; k < steps; ++k) {
    try {
      sim.Step(next_action(k));
    } catch (const gw::sim::SimulationError& e) {
      spdlog::error("{}", e.what());
      status = 1;
      break;
    }
    const auto& o = sim.output();
    csv << o.step << ',' << o.t_s << ',' << o.inserted_mm << ',' << o.rotation_rad << ','
        << o.tip_mm.x() << ',' << o.tip_mm.y() << ',' << o.tip_mm.z() << ','
        << vessel.branches()[o.tip_branch].name << ',' << o.max_contact_force_n << ','
        << (o.signals.entangled ? 1 : 0) << '\n';
    tip_path.push_back(o.tip_mm);
    if (renderer) {
      renderer->Render(o.shape_mm, sim.wire().outer_radius_mm, static_cast<uint64_t>(k), &frame);
      video.write(frame);
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_report > std::chrono::seconds(5) || k + 1 == steps) {
      const double elapsed = std::chrono::duration<double>(now - start).count();
      spdlog::info("step {}/{}: inserted {:.1f} mm, tip in {}, {:.0f} steps/s", k + 1, steps,
                   o.inserted_mm, vessel.branches()[o.tip_branch].name, (k + 1) / elapsed);
      last_report = now;
    }
  }
  if (sim.clamped_actions() > 0) {
    spdlog::warn(
        "{} of {} actions were outside the limits (rotation +-{} rad/s, translation "
        "+-{} mm/s) or not finite, and were clamped",
        sim.clamped_actions(), steps, limits.max_rotation_rad_s, limits.max_translation_mm_s);
  }
  const cv::Mat picture = gw::sim::DrawScene(vessel, sim.output().shape_mm, tip_path,
                                             vessel.name() + ", " + sim_config.wire().name() +
                                                 ", step " + std::to_string(sim.output().step));
  WritePicture(out, "wire.png", picture);
  spdlog::info("wrote {}", out.string());
  return status;
}

// sweep: the simplest manoeuvre, repeated for every base angle: turn the wire at the insertion
// to the angle, then push straight on. Shows which base angle leads into which branch and how
// far a plain push gets there (DIR/sweep.csv, DIR/sweep.png with the final wires).
int Sweep(const gw::deploy::CommandLine& cli) {
  const Setup setup = ReadSetup(cli);
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel(setup.vessel);
  const int step_deg = static_cast<int>(cli.GetInt("angle-step-deg", 1, 180));
  const double push_mm = static_cast<double>(cli.GetInt("push-mm", 1, 400));
  const double speed = 0.5 * setup.limits.max_translation_mm_s;
  const std::filesystem::path out = cli.Get("out");
  std::ofstream csv = CreateOutput(out, "sweep.csv");
  csv << "base_angle_deg,first_branch_entered,final_branch,final_depth_mm,tip_x_mm,tip_y_mm,"
         "tip_z_mm,max_contact_force_n,entangled_steps\n";
  std::printf("push %.0f mm at %.1f mm/s after turning the base at the insertion\n", push_mm,
              speed);
  std::printf("%10s  %-30s %-30s %9s %9s\n", "base angle", "first branch entered", "tip ends in",
              "depth", "max force");
  std::vector<gw::sim::ScenePath> paths;
  for (int deg = 0; deg < 360; deg += step_deg) {
    gw::sim::Simulator sim(setup.sim, vessel, setup.period_s, setup.limits);
    try {
      const gw::sim::TurnThenPushResult r =
          gw::sim::TurnThenPush(sim, deg * 3.14159265358979323846 / 180.0, push_mm, speed);
      const std::string first_name =
          r.first_branch_entered < 0 ? "-" : vessel.branches()[r.first_branch_entered].name;
      const std::string& final_name = vessel.branches()[r.final_branch].name;
      const Eigen::Vector3d& tip = sim.output().tip_mm;
      csv << deg << ',' << first_name << ',' << final_name << ',' << r.final_depth_mm << ','
          << tip.x() << ',' << tip.y() << ',' << tip.z() << ',' << r.max_contact_force_n << ','
          << r.entangled_steps << '\n';
      std::printf("%6d deg  %-30s %-30s %6.1f mm %7.2f N\n", deg, first_name.c_str(),
                  final_name.c_str(), r.final_depth_mm, r.max_contact_force_n);
      paths.push_back({r.tip_path_mm, cv::Scalar(200, 120, 30), 1});
    } catch (const gw::sim::SimulationError& e) {
      spdlog::error("base angle {} deg: {}", deg, e.what());
      csv << deg << ",simulation error,,,,,,,\n";
    }
  }
  const cv::Mat picture = gw::sim::DrawScene(vessel, {}, paths, {},
                                             vessel.name() + ", " + setup.sim.wire().name() +
                                                 ": tip paths, turn then push, every " +
                                                 std::to_string(step_deg) + " deg");
  WritePicture(out, "sweep.png", picture);
  spdlog::info("wrote {}", out.string());
  return 0;
}

// reach: the steering probe for every navigable branch (or --branch), one fresh simulator each.
int Reach(const gw::deploy::CommandLine& cli) {
  const Setup setup = ReadSetup(cli);
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel(setup.vessel);
  const int max_steps = static_cast<int>(cli.GetInt("max-steps", 1, 100000));
  std::vector<int> branches;
  if (cli.IsSet("branch")) {
    const int b = vessel.BranchIndex(cli.Get("branch"));
    if (b < 0) {
      throw UsageError("--branch '" + cli.Get("branch") + "' is not a branch of " + vessel.name());
    }
    branches.push_back(b);
  } else {
    for (int b = 0; b < static_cast<int>(vessel.branches().size()); ++b) {
      if (vessel.branches()[b].navigable) branches.push_back(b);
    }
  }
  const std::filesystem::path out = cli.Get("out");
  std::ofstream csv = CreateOutput(out, "reach.csv");
  csv << "branch,parent,length_mm,entered,deepest_mm,reached_end,steps,max_contact_force_n\n";
  std::printf(
      "the tip steered into each branch by a probe that knows the wire's 3-D shape and "
      "the centrelines,\nat most %d control steps each: what it reaches can be reached, "
      "what it misses may still be\n",
      max_steps);
  std::printf("%-28s %-26s %8s %8s %9s %4s %6s %9s\n", "branch", "parent", "length", "entered",
              "deepest", "end", "steps", "max force");
  std::vector<gw::sim::ScenePath> paths;
  int status = 0;
  for (int b : branches) {
    const std::string& name = vessel.branches()[b].name;
    const int parent = vessel.parent_of(b);
    const std::string parent_name = parent < 0 ? "-" : vessel.branches()[parent].name;
    gw::sim::Simulator sim(setup.sim, vessel, setup.period_s, setup.limits);
    try {
      const gw::sim::SteerToBranchResult r = gw::sim::SteerToBranch(sim, b, max_steps);
      csv << name << ',' << parent_name << ',' << r.branch_length_mm << ',' << (r.entered ? 1 : 0)
          << ',' << r.deepest_mm << ',' << (r.reached_end ? 1 : 0) << ',' << r.steps << ','
          << r.max_contact_force_n << '\n';
      std::printf("%-28s %-26s %5.1f mm %8s %6.1f mm %4s %6d %7.2f N\n", name.c_str(),
                  parent_name.c_str(), r.branch_length_mm, r.entered ? "yes" : "no", r.deepest_mm,
                  r.reached_end ? "yes" : "no", r.steps, r.max_contact_force_n);
      std::fflush(stdout);
      // Green: to the end; orange: entered; red: never entered.
      const cv::Scalar colour = r.reached_end ? cv::Scalar(40, 160, 40)
                                : r.entered   ? cv::Scalar(0, 140, 255)
                                              : cv::Scalar(40, 40, 220);
      paths.push_back({r.tip_path_mm, colour, 1});
    } catch (const gw::sim::SimulationError& e) {
      spdlog::error("{}: {}", name, e.what());
      csv << name << ',' << parent_name << ",simulation error,,,,,\n";
      status = 1;
    }
  }
  // Which targets lie within the success radius of a tip position some run reached, by branch
  // and over the task's target distribution (branches weighted by their length).
  std::vector<Eigen::Vector3d> reached;
  for (const auto& path : paths) {
    reached.insert(reached.end(), path.points_mm.begin(), path.points_mm.end());
  }
  const double radius_mm = setup.actor.task().success_radius_mm();
  std::printf("\ntargets within %.0f mm (the success radius) of a tip position reached above\n",
              radius_mm);
  double weighted = 0, total_mm = 0;
  for (int b : branches) {
    const double share = gw::sim::CentrelineShareWithin(vessel, b, reached, radius_mm);
    std::printf("%-28s %5.1f %%\n", vessel.branches()[b].name.c_str(), 100 * share);
    weighted += share * vessel.BranchLength(b);
    total_mm += vessel.BranchLength(b);
  }
  std::printf("%-28s %5.1f %%\n", "all (by length)", 100 * weighted / total_mm);
  const cv::Mat picture = gw::sim::DrawScene(
      vessel, {}, paths, {},
      vessel.name() + ", " + setup.sim.wire().name() +
          ": steered tip paths (green: to the end, orange: entered, red: not entered)");
  WritePicture(out, "reach.png", picture);
  spdlog::info("wrote {}", out.string());
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-sim", "Runs the guidewire simulator on a vessel model.");
  std::string built_in_names;
  for (const std::string& name : gw::sim::BuiltInVesselNames()) built_in_names += name + ", ";
  cli.AddFlag("vessel", "NAME|FILE",
              "a built-in model (" + built_in_names +
                  "see sim_core/anatomy/built_in_vessels.h) or a centreline JSON file (default: "
                  "the config's task.vessel)",
              "");
  cli.AddFlag("wire", "NAME|FILE", "radifocus_m, steve_parity or a WireConfig text file",
              "radifocus_m");
  cli.AddFlag("config", "FILE", "actor config whose task and sim blocks are used",
              gw::deploy::DefaultConfigPath("actor_worker"));
  cli.AddFlag("log-level", "LEVEL", std::string(gw::deploy::kLogLevels), "info");

  gw::deploy::CommandLine& run =
      cli.AddSubcommand("run", "Drives the wire with an action script or a built-in policy.");
  run.AddFlag("actions", "FILE|random|wiggle", "action CSV or a built-in policy", "random");
  run.AddFlag("steps", "N", "control steps; an action CSV runs all its rows unless given", "300");
  run.AddFlag("seed", "S", "seed of the random policy", "1");
  run.AddFlag("out", "DIR", "output folder", "gw-sim-out");
  run.AddSwitch("video", "also write a synthetic fluoroscopy video, DIR/fluoro.avi");

  gw::deploy::CommandLine& sweep = cli.AddSubcommand(
      "sweep", "Turns the base to each angle, pushes, and maps where the tip went.");
  sweep.AddFlag("angle-step-deg", "DEG", "base angles every DEG degrees", "15");
  sweep.AddFlag("push-mm", "MM", "how far to push after turning", "60");
  sweep.AddFlag("out", "DIR", "output folder", "gw-sim-out");

  gw::deploy::CommandLine& reach =
      cli.AddSubcommand("reach", "Steers the tip into each branch and records how deep it gets.");
  reach.AddFlag("branch", "NAME", "only this branch (default: every navigable one)", "");
  reach.AddFlag("max-steps", "N", "control steps per branch at most", "600");
  reach.AddFlag("out", "DIR", "output folder", "gw-sim-out");

  gw::deploy::CommandLine& export_vessel =
      cli.AddSubcommand("export-vessel", "Writes the vessel model as a centreline JSON file.");
  export_vessel.AddFlag("out", "FILE", "the JSON file to write", "vessel.json");

  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-sim", -1, cli.Get("log-level"));
    const std::string command = cli.subcommand();
    if (command == "run") return Run(run);
    if (command == "sweep") return Sweep(sweep);
    if (command == "reach") return Reach(reach);
    const gw::sim::VesselSpec spec = gw::sim::LoadVesselSpec(ReadSetup(export_vessel).vessel);
    std::ofstream json(export_vessel.Get("out"));
    json << gw::sim::VesselToJson(spec);
    json.close();
    if (!json) throw std::runtime_error("cannot write " + export_vessel.Get("out"));
    return 0;
  });
}
