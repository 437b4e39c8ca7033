// sim_bench: control steps per second of the guidewire simulator on one core, on the task's
// vessel (the default config's: the built-in porcine_liver_v2; --vessel picks another) with the
// wire pushed past the trifurcation and pressing on the walls, under random and "wiggle"
// actions; then the long insertion: the same simulator config on aortic_route_v1, the wire
// 100-900 mm in, its cost per step against the number of nodes with a straight-line fit.
// Prints one JSON object.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/process_config.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/physics/simulator.h"

namespace {

using gw::sim::Action;
using Clock = std::chrono::steady_clock;

struct Figures {
  double steps_per_s = 0, real_time_factor = 0, newton_per_step = 0, nodes = 0;
  double contact_nodes = 0, max_force_n = 0;
};

template <class Policy>
Figures Measure(const gw::config::SimConfig& config, const gw::sim::VesselTree& liver,
                double period_s, int steps, Policy policy) {
  gw::sim::Simulator sim(config, liver, period_s);
  // Warm-up: 75 mm in (the trifurcation is 40 mm above the insertion point), in contact.
  while (sim.state().inserted_mm < 85) sim.Step(Action{1.0, 10.0});
  long newton = 0;
  double nodes = 0, contacts = 0, max_force = 0;
  const auto start = Clock::now();
  for (int k = 0; k < steps; ++k) {
    Action a = policy(k);
    // Keep the insertion between 70 and 160 mm so the wire stays past the trifurcation.
    if (sim.state().inserted_mm < 70) a.translation_mm_s = std::abs(a.translation_mm_s);
    if (sim.state().inserted_mm > 160) a.translation_mm_s = -std::abs(a.translation_mm_s);
    const auto& out = sim.Step(a);
    newton += out.newton_iterations;
    nodes += sim.state().num_active;
    for (int i = 0; i + 2 < sim.state().num_active; ++i) {
      contacts += sim.state().normal_force_n[i] > 0;
    }
    max_force = std::max(max_force, out.max_contact_force_n);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  Figures f;
  f.steps_per_s = steps / seconds;
  f.real_time_factor = f.steps_per_s * period_s;
  f.newton_per_step = static_cast<double>(newton) / steps;
  f.nodes = nodes / steps;
  f.contact_nodes = contacts / steps;
  f.max_force_n = max_force;
  return f;
}

// The long-insertion case: the wire pushed up aortic_route_v1 from the groin, held at each
// depth of `depths_mm` for `steps` control steps (rotating, translating back and forth a few
// millimetres), timed there. The step's cost against the number of simulated nodes.
struct DepthFigures {
  double depth_mm = 0, nodes = 0, steps_per_s = 0, us_per_step = 0, newton_per_step = 0;
};

std::vector<DepthFigures> MeasureLongInsertion(gw::config::SimConfig config, double period_s,
                                               int steps, const std::vector<double>& depths_mm) {
  config.set_max_inserted_length_mm(1500);
  const gw::sim::VesselTree route = gw::sim::LoadVessel("aortic_route_v1");
  gw::sim::Simulator sim(config, route, period_s);
  std::vector<DepthFigures> figures;
  int k_total = 0;
  for (double depth : depths_mm) {
    std::cerr << "sim_bench: long insertion, " << steps << " steps at " << depth << " mm...\n";
    // Pushed at full speed, the rotation turning back and forth so the tip does not hold on
    // one wall.
    while (sim.state().inserted_mm < depth) {
      sim.Step(Action{(k_total++ / 20) % 2 ? 1.0 : -1.0, 10.0});
    }
    long newton = 0;
    double nodes = 0;
    const auto start = Clock::now();
    for (int k = 0; k < steps; ++k) {
      const Action a{(k / 4) % 2 ? 3.0 : -3.0, (k / 6) % 2 ? -5.0 : 5.0};
      newton += sim.Step(a).newton_iterations;
      nodes += sim.state().num_active;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    DepthFigures f;
    f.depth_mm = depth;
    f.nodes = nodes / steps;
    f.steps_per_s = steps / seconds;
    f.us_per_step = 1e6 * seconds / steps;
    f.newton_per_step = static_cast<double>(newton) / steps;
    figures.push_back(f);
  }
  return figures;
}

// Least squares us_per_step = a + b nodes; r^2 says how straight the line is.
std::string LinearFitJson(const std::vector<DepthFigures>& figures) {
  const double n = static_cast<double>(figures.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (const DepthFigures& f : figures) {
    sx += f.nodes;
    sy += f.us_per_step;
    sxx += f.nodes * f.nodes;
    sxy += f.nodes * f.us_per_step;
    syy += f.us_per_step * f.us_per_step;
  }
  const double cov = sxy - sx * sy / n, var_x = sxx - sx * sx / n, var_y = syy - sy * sy / n;
  const double b = var_x > 0 ? cov / var_x : 0, a = (sy - b * sx) / n;
  const double r2 = var_x > 0 && var_y > 0 ? cov * cov / (var_x * var_y) : 0;
  char buffer[192];
  std::snprintf(buffer, sizeof buffer,
                "{\"us_per_step_at_0_nodes\": %.1f, \"us_per_node\": %.2f, \"r2\": %.4f}", a, b,
                r2);
  return buffer;
}

std::string Json(const Figures& f) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "{\"control_steps_per_s\": %.1f, \"real_time_factor\": %.1f, "
                "\"newton_iterations_per_step\": %.2f, \"mean_nodes\": %.1f, "
                "\"mean_nodes_in_contact\": %.1f, \"max_contact_force_n\": %.2f}",
                f.steps_per_s, f.real_time_factor, f.newton_per_step, f.nodes, f.contact_nodes,
                f.max_force_n);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("sim_bench", "Guidewire simulator speed on the porcine liver model.");
  cli.AddFlag("steps", "N", "control steps per action source", "3000");
  cli.AddFlag("config", "FILE", "actor config whose sim block and vessel are used",
              gw::deploy::DefaultConfigPath("actor_worker"));
  cli.AddFlag("vessel", "NAME|FILE", "vessel model instead of the config's task.vessel");
  cli.AddFlag("long-steps", "N",
              "control steps at each depth of the long insertion (aortic_route_v1, 100-900 mm "
              "in); 0 leaves it out",
              "300");
  try {
    if (!cli.Parse(argc, argv)) {
      std::cout << cli.Usage();
      return 0;
    }
    gw::config::ActorWorkerConfig actor;
    gw::config::LoadConfigFile(cli.Get("config"), &actor);
    const double period_s = 1.0 / actor.task().control_frequency_hz();
    const int steps = static_cast<int>(cli.GetInt("steps", 1, 10000000));
    const std::string vessel_name =
        cli.Get("vessel").empty() ? actor.task().vessel() : cli.Get("vessel");
    const gw::sim::VesselTree liver = gw::sim::LoadVessel(vessel_name);
    std::mt19937_64 rng(1);
    auto uniform = [&](double lo, double hi) {
      return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    };
    std::cerr << "sim_bench: " << steps << " random-action steps...\n";
    const Figures random = Measure(actor.sim(), liver, period_s, steps, [&](int) {
      return Action{uniform(-6.28, 6.28), uniform(-10, 10)};
    });
    std::cerr << "sim_bench: " << steps << " wiggle steps...\n";
    const Figures wiggle = Measure(actor.sim(), liver, period_s, steps, [](int k) {
      // Rotate back and forth every 4 steps while pushing and pulling every 12.
      return Action{(k / 4) % 2 ? 6.28 : -6.28, (k / 12) % 2 ? -5.0 : 5.0};
    });
    // The same random actions with each linear solver (the issue asks to measure and keep the
    // fastest for one wire).
    std::string solvers;
    for (auto [name, kind] : {std::pair{"lapack_band", gw::config::StepperConfig::LAPACK_BAND},
                              std::pair{"eigen_ldlt", gw::config::StepperConfig::EIGEN_LDLT},
                              std::pair{"cholmod", gw::config::StepperConfig::CHOLMOD}}) {
      gw::config::SimConfig config = actor.sim();
      config.mutable_stepper()->set_linear_solver(kind);
      std::mt19937_64 solver_rng(2);
      std::cerr << "sim_bench: " << steps / 2 << " random steps with " << name << "...\n";
      const Figures f = Measure(config, liver, period_s, steps / 2, [&](int) {
        const double r = static_cast<double>(solver_rng() >> 11) * 0x1.0p-53;
        const double t = static_cast<double>(solver_rng() >> 11) * 0x1.0p-53;
        return Action{-6.28 + 12.56 * r, -10 + 20 * t};
      });
      char item[96];
      std::snprintf(item, sizeof item, "%s\"%s\": %.1f", solvers.empty() ? "" : ", ", name,
                    f.steps_per_s);
      solvers += item;
    }
    std::string long_insertion = "null";
    if (const int long_steps = static_cast<int>(cli.GetInt("long-steps", 0, 10000000));
        long_steps > 0) {
      const std::vector<DepthFigures> depths = MeasureLongInsertion(
          actor.sim(), period_s, long_steps, {100, 200, 300, 400, 500, 600, 700, 800, 900});
      long_insertion =
          "{\"vessel\": \"aortic_route_v1\", \"max_inserted_length_mm\": 1500, \"by_depth\": [";
      for (size_t i = 0; i < depths.size(); ++i) {
        const DepthFigures& d = depths[i];
        char item[320];
        std::snprintf(item, sizeof item,
                      "%s\n   {\"inserted_mm\": %.0f, \"mean_nodes\": %.1f, "
                      "\"control_steps_per_s\": %.1f, \"us_per_step\": %.1f, "
                      "\"us_per_node_step\": %.2f, \"newton_iterations_per_step\": %.2f, "
                      "\"us_per_node_newton_iteration\": %.3f}",
                      i == 0 ? "" : ",", d.depth_mm, d.nodes, d.steps_per_s, d.us_per_step,
                      d.us_per_step / d.nodes, d.newton_per_step,
                      d.us_per_step / (d.nodes * d.newton_per_step));
        long_insertion += item;
      }
      long_insertion += "],\n  \"linear_fit\": " + LinearFitJson(depths) + "}";
    }
    std::printf(
        "{\"vessel\": \"%s\", \"wire\": \"%s\", \"substeps\": %d,\n"
        " \"control_steps_per_s\": %.1f, \"real_time_factor\": %.1f,\n"
        " \"random\": %s,\n \"wiggle\": %s,\n"
        " \"control_steps_per_s_by_solver\": {%s},\n"
        " \"long_insertion\": %s}\n",
        vessel_name.c_str(), actor.sim().wire().name().c_str(),
        actor.sim().stepper().substeps_per_control_step(), random.steps_per_s,
        random.real_time_factor, Json(random).c_str(), Json(wiggle).c_str(), solvers.c_str(),
        long_insertion.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "sim_bench: " << e.what() << "\n";
    return 1;
  }
}
