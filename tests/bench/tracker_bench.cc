// tracker_bench: accuracy and speed of the fluoroscopy tracker on simulated episodes with ground
// truth. Random, wiggle and straight-push episodes on the default vessel (the actor config's
// task.vessel) and on a Y phantom, each rendered at the default photon count, at 1/4 and at 1/16
// of it, with and without contrast; one WireTracker per sequence, OpenCV on one thread, frames
// of the configured C-arm (1024 x 1024 by default) and of --frame-px (512: the detector of
// before, same pixel pitch, a smaller field of view). Every valid tip is back-projected onto the
// vessel (tracker/registration/) and compared with the simulator's 3-D tip and tip branch.
// Prints one JSON object: per frame size, per condition and overall, the measures of
// tracker/synthetic/tracking_accuracy.h, the time per frame (tracking) and per back-projection.
// Progress goes to stderr.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/sample_stats.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/physics/simulator.h"
#include "tests/sim_core/sim_fixtures.h"
#include "tracker/core/tracker_config.h"
#include "tracker/core/wire_tracker.h"
#include "tracker/registration/vessel_registration.h"
#include "tracker/synthetic/simulated_sequence.h"
#include "tracker/synthetic/tracking_accuracy.h"

namespace {

using Clock = std::chrono::steady_clock;
using gw::tracker::Manoeuvre;

struct Timing {
  std::vector<double> ms;
  void Merge(const Timing& other) { ms.insert(ms.end(), other.ms.begin(), other.ms.end()); }
  double Quantile(double q) const { return gw::deploy::Quantile(ms, q); }
  double FramesPerSecond() const {
    double total = 0;
    for (double m : ms) total += m;
    return total > 0 ? 1000.0 * ms.size() / total : 0;
  }
};

struct Condition {
  gw::tracker::TrackingAccuracy accuracy;
  gw::tracker::BackProjectionAccuracy back_projection;
  Timing timing, back_projection_timing;
  void Merge(const Condition& other) {
    accuracy.Merge(other.accuracy);
    back_projection.Merge(other.back_projection);
    timing.Merge(other.timing);
    back_projection_timing.Merge(other.back_projection_timing);
  }
};

std::string Json(const Condition& c) {
  const gw::tracker::AccuracySummary a = c.accuracy.Summary();
  const gw::tracker::BackProjectionSummary b = c.back_projection.Summary();
  const Timing& t = c.timing;
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer,
                "{\"frames\": %d, \"visible_frames\": %d, \"tip_error_mean_mm\": %.3f, "
                "\"tip_error_p95_mm\": %.3f, \"tip_error_max_mm\": %.3f, "
                "\"point_error_mean_mm\": %.3f, \"valid_fraction\": %.4f, "
                "\"false_tip_fraction\": %.4f, \"ms_per_frame_p50\": %.2f, "
                "\"ms_per_frame_p99\": %.2f, \"frames_per_s\": %.1f, "
                "\"back_projected_fraction\": %.4f, \"world_tip_error_mean_mm\": %.3f, "
                "\"world_tip_error_p95_mm\": %.3f, \"tip_branch_agreement\": %.4f, "
                "\"back_projection_ms_p50\": %.3f, \"back_projection_ms_p99\": %.3f}",
                a.frames, a.visible_frames, a.tip_error_mean_mm, a.tip_error_p95_mm,
                a.tip_error_max_mm, a.point_error_mean_mm, a.valid_fraction, a.false_tip_fraction,
                t.Quantile(0.5), t.Quantile(0.99), t.FramesPerSecond(), b.fitted_fraction,
                b.tip_error_mean_mm, b.tip_error_p95_mm, b.branch_agreement,
                c.back_projection_timing.Quantile(0.5), c.back_projection_timing.Quantile(0.99));
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("tracker_bench",
                              "Tracker accuracy and speed on simulated fluoroscopy.");
  cli.AddFlag("config", "FILE", "actor config: task, simulator and C-arm",
              gw::deploy::DefaultConfigPath("actor_worker"));
  cli.AddFlag("tracker-config", "FILE", "tracker config (its geometry is set from the C-arm)",
              gw::deploy::DefaultConfigPath("tracker"));
  cli.AddFlag("steps", "N", "control steps per episode", "150");
  cli.AddFlag("seed", "S", "seed of the episodes and the image noise", "1");
  cli.AddFlag("frame-px", "N[,N...]",
              "square frame sizes to measure besides the config's (same pixel pitch)", "512");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    cv::setNumThreads(1);
    gw::config::ActorWorkerConfig actor;
    gw::config::LoadConfigFile(cli.Get("config"), &actor);
    gw::config::TrackerConfig base;
    gw::config::LoadConfigFile(cli.Get("tracker-config"), &base,
                               [&](gw::config::ConfigChecker& checker) {
                                 gw::tracker::CheckTrackerConfig(base, checker);
                               });
    const int steps = static_cast<int>(cli.GetInt("steps", 10, 100000));
    const uint64_t seed = static_cast<uint64_t>(cli.GetInt("seed", 0, 1 << 30));
    const double period_s = 1.0 / actor.task().control_frequency_hz();
    const gw::sim::ActionLimits limits{actor.task().max_rotation_speed_rad_s(),
                                       actor.task().max_translation_speed_mm_s()};
    const double default_photons = gw::sim::FluoroscopyOptions{}.photons_per_pixel;

    struct Vessel {
      std::string name;
      gw::sim::VesselTree tree;
    };
    std::vector<Vessel> vessels;
    vessels.push_back({actor.task().vessel(),
                       gw::sim::VesselTree(gw::sim::LoadVesselSpec(actor.task().vessel()))});
    vessels.push_back({"y_phantom", gw::sim::VesselTree(gw::sim::testing::YBifurcation(40))});

    // The config's frame size first, then the others: the same episodes and pixel pitch.
    std::vector<int> sizes = {actor.sim().imaging().width_px()};
    {
      std::stringstream list(cli.Get("frame-px"));
      for (std::string item; std::getline(list, item, ',');) {
        const int px = std::stoi(item);
        if (px < 64 || px > 4096) throw gw::deploy::UsageError("--frame-px: 64..4096, not " + item);
        if (std::find(sizes.begin(), sizes.end(), px) == sizes.end()) sizes.push_back(px);
      }
    }
    std::ostringstream json;
    json << "{\"benchmark\": \"tracker_bench\", \"default_frame_px\": \""
         << actor.sim().imaging().width_px() << "x" << actor.sim().imaging().height_px()
         << "\", \"default_photons_per_pixel\": " << default_photons
         << ", \"opencv_threads\": 1, \"frame_sizes\": {";
    const auto start = Clock::now();
    for (size_t size_index = 0; size_index < sizes.size(); ++size_index) {
      gw::config::ImagingConfig imaging = actor.sim().imaging();
      if (size_index > 0) {
        imaging.set_width_px(sizes[size_index]);
        imaging.set_height_px(sizes[size_index]);
      }
      gw::config::SimConfig sim = actor.sim();
      *sim.mutable_imaging() = imaging;
      const std::string size_name =
          std::to_string(imaging.width_px()) + "x" + std::to_string(imaging.height_px());
      std::map<std::string, Condition> by_condition;
      Condition overall;
      for (const Vessel& vessel : vessels) {
        const gw::sim::CArm carm(gw::sim::CArmFromConfig(imaging, vessel.tree));
        for (Manoeuvre manoeuvre :
             {Manoeuvre::kRandom, Manoeuvre::kWiggle, Manoeuvre::kStraightPush}) {
          const gw::tracker::SimulatedEpisode episode = gw::tracker::SimulateEpisode(
              sim, vessel.tree, period_s, limits, manoeuvre, steps, seed);
          const gw::config::TrackerConfig config =
              gw::tracker::TrackerConfigFor(carm, vessel.tree, 2 * episode.wire_radius_mm, base);
          const double margin_px =
              2 * config.wire_diameter_mm() * carm.magnification() / carm.geometry().pixel_pitch_mm;
          for (double photon_scale : {1.0, 0.25, 1.0 / 16}) {
            for (bool contrast : {true, false}) {
              gw::sim::FluoroscopyOptions options;
              options.photons_per_pixel = default_photons * photon_scale;
              options.contrast = contrast;
              options.seed = seed;
              const gw::sim::FluoroscopyRenderer renderer(vessel.tree, carm, options);
              gw::tracker::WireTracker tracker(config);
              gw::tracker::VesselRegistration registration(
                  vessel.tree, carm, config.back_projection(),
                  config.tip_filter().reacquire_after_frames());
              Condition condition;
              std::vector<Eigen::Vector2d> points_px;
              for (size_t k = 0; k < episode.shapes_mm.size(); ++k) {
                const cv::Mat frame = gw::tracker::RenderStep(episode, renderer, k);
                const auto t0 = Clock::now();
                const gw::tracker::TrackResult& result = tracker.Track(frame);
                const auto t1 = Clock::now();
                condition.timing.ms.push_back(
                    std::chrono::duration<double, std::milli>(t1 - t0).count());
                points_px.clear();
                for (const auto& p : result.points_mm)
                  points_px.push_back(tracker.plane().ToPixel(p));
                const gw::tracker::BackProjection& fit = registration.Fit(
                    result.tip_valid ? result.wire_px : std::vector<Eigen::Vector2d>{}, points_px);
                condition.back_projection_timing.ms.push_back(
                    std::chrono::duration<double, std::milli>(Clock::now() - t1).count());
                if (result.tip_valid) {
                  condition.back_projection.Add(
                      fit.valid, fit.valid ? fit.points_world_mm.front() : Eigen::Vector3d::Zero(),
                      episode.tip_world_mm[k],
                      fit.valid && gw::tracker::BranchHoldsTip(vessel.tree, fit.tip_branch,
                                                               episode.tip_branch[k],
                                                               episode.tip_world_mm[k]));
                }
                const Eigen::Vector2d tip = episode.tip_px[k];
                const bool in_view = tip.x() > margin_px && tip.y() > margin_px &&
                                     tip.x() < carm.geometry().width_px - margin_px &&
                                     tip.y() < carm.geometry().height_px - margin_px;
                condition.accuracy.Add(in_view, episode.truth_mm[k], result.tip_valid,
                                       result.points_mm);
              }
              char key[160];
              std::snprintf(key, sizeof key, "%s/%s/%s/photons_%g/%s", size_name.c_str(),
                            vessel.name.c_str(), gw::tracker::ManoeuvreName(manoeuvre).c_str(),
                            photon_scale, contrast ? "contrast" : "no_contrast");
              const auto summary = condition.accuracy.Summary();
              const auto world = condition.back_projection.Summary();
              std::fprintf(stderr,
                           "[tracker_bench] %-48s tip %.2f mm (p95 %.2f), valid %.3f, %.1f "
                           "frames/s; 3-D tip %.2f mm, branch %.3f; %.0f s\n",
                           key, summary.tip_error_mean_mm, summary.tip_error_p95_mm,
                           summary.valid_fraction, condition.timing.FramesPerSecond(),
                           world.tip_error_mean_mm, world.branch_agreement,
                           std::chrono::duration<double>(Clock::now() - start).count());
              // Conditions pool over vessels and manoeuvres by photon count and contrast.
              char pooled[96];
              std::snprintf(pooled, sizeof pooled, "photons_%g/%s", photon_scale,
                            contrast ? "contrast" : "no_contrast");
              by_condition[pooled].Merge(condition);
              by_condition[std::string(key)] = condition;
              overall.Merge(condition);
            }
          }
        }
      }
      json << (size_index > 0 ? ", " : "") << "\"" << size_name
           << "\": {\"overall\": " << Json(overall) << ", \"conditions\": {";
      bool first = true;
      for (const auto& [name, value] : by_condition) {
        json << (first ? "" : ", ") << "\"" << name << "\": " << Json(value);
        first = false;
      }
      json << "}}";
    }
    json << "}}\n";
    std::cout << json.str();
    return 0;
  });
}
