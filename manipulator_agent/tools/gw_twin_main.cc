// gw-twin: the digital twin bench. A simulated phantom (sim_core, the actor config's vessel,
// simulator and C-arm) behind the device protocol on a pseudo-terminal, so gw-manipulator's
// serial backend drives it exactly as it would drive hardware; and the synthetic fluoroscopy of
// it published as FluoroFrame at the task's control rate (7.5 Hz), for gw-tracker.
//
//   gw-twin [--path-file F] [--link PATH] [--run-dir D] [--seconds S] [--domain N]
//
// The simulator's ground truth (tip, branch, inserted length, forces) goes to the twin's log and
// to D/twin_truth.csv, one row per published frame; never onto the domain, where the policy
// could see it. Ends after --seconds or on SIGINT / SIGTERM; exit 0.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>

#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/sample_stats.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/dds/participant.h"
#include "manipulator_agent/device/device_firmware.h"
#include "manipulator_agent/device/pty_port.h"
#include "manipulator_agent/twin/twin_motion_model.h"
#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/imaging/fluoroscopy.h"
#include "sim_core/physics/sim_config.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace tb = gw::tb::v2;

// What the renderer needs of one simulated instant.
struct Snapshot {
  uint64_t wire_step = 0;
  gw::sim::StepOutput wire;
};

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-twin",
                              "The digital twin bench: a simulated phantom behind the device "
                              "protocol, and its fluoroscopy on the domain.");
  gw::deploy::AddProcessFlags(cli, "actor_worker");
  cli.AddFlag("path-file", "FILE", "write the device terminal's path here");
  cli.AddFlag("link", "PATH", "a symbolic link at PATH to the device terminal");
  cli.AddFlag("run-dir", "DIR", "the twin's ground truth: DIR/twin_truth.csv");
  cli.AddFlag("seconds", "S", "end after S seconds");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-twin", -1, cli.Get("log-level"));
    gw::deploy::ShutdownSignal::Install();
    gw::config::ActorWorkerConfig config;
    if (gw::deploy::LoadProcessConfig(cli, "actor_worker", &config,
                                      [&](gw::config::ConfigChecker& c) {
                                        gw::sim::CheckSimConfig(config.sim(), "sim.", c);
                                      }) == gw::deploy::ConfigAction::kPrinted) {
      return 0;
    }
    const gw::sim::VesselTree vessel = gw::sim::LoadVessel(config.task().vessel());
    const double period_s = 1.0 / config.task().control_frequency_hz();
    gw::manipulator::TwinSettings twin_settings;
    twin_settings.wire_at_home_mm = config.sim().initial_inserted_length_mm();
    twin_settings.carriage.travel_max_mm =
        std::max(twin_settings.carriage.travel_max_mm, config.sim().max_inserted_length_mm());
    auto model = std::make_unique<gw::manipulator::TwinMotionModel>(
        twin_settings, config.sim(), vessel, period_s,
        gw::sim::ActionLimits{config.task().max_rotation_speed_rad_s(),
                              config.task().max_translation_speed_mm_s()});
    gw::manipulator::TwinMotionModel* twin = model.get();
    gw::manipulator::FirmwareSettings firmware_settings;
    firmware_settings.force_sensor = true;
    const auto start = Clock::now();
    auto now_ms = [&] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count();
    };
    gw::manipulator::DeviceFirmware firmware(std::move(model), firmware_settings, now_ms());
    gw::manipulator::PtyPort port(cli.IsSet("path-file") ? cli.Get("path-file") : "",
                                  cli.IsSet("link") ? cli.Get("link") : "");

    gw::dds::Participant participant(gw::dds::ParticipantOptionsFor(config.dds(), "twin"));
    auto frames = participant.MakeWriter<tb::FluoroFrame>();
    std::ofstream truth;
    if (cli.IsSet("run-dir")) {
      std::filesystem::create_directories(cli.Get("run-dir"));
      truth.open(cli.Get("run-dir") + "/twin_truth.csv");
      if (!truth) throw std::runtime_error(cli.Get("run-dir") + "/twin_truth.csv: cannot write");
      truth << "frame_seq,stamp_s,wire_step,inserted_mm,rotation_rad,tip_x_mm,tip_y_mm,tip_z_mm,"
               "tip_branch,max_contact_n,base_force_n\n";
    }
    spdlog::info("twin of {} on {}; FluoroFrame {}x{} every {:.3f} s on domain {}", vessel.name(),
                 port.path(), config.sim().imaging().width_px(), config.sim().imaging().height_px(),
                 period_s, participant.domain_id());

    // The renderer runs beside the device loop: a 1024 x 1024 frame takes longer than the
    // device may wait for an answer. It takes the newest wire the loop left it.
    std::mutex mutex;
    std::condition_variable wake;
    Snapshot shared;
    bool stop = false;
    std::thread renderer_thread([&] {
      const gw::sim::FluoroscopyRenderer renderer(vessel, twin->simulator().carm(),
                                                  gw::sim::FluoroscopyOptions{});
      const double radius_mm = twin->simulator().wire().outer_radius_mm;
      const float pitch_mm = static_cast<float>(config.sim().imaging().pixel_pitch_mm());
      uint64_t frame_seq = 0;
      const uint64_t report_every_frames =
          std::max<uint64_t>(1, static_cast<uint64_t>(std::lround(10.0 / period_s)));  // 10 s
      cv::Mat image;
      std::vector<double> render_ms;
      auto next = Clock::now();
      while (true) {
        Snapshot snapshot;
        {
          std::unique_lock lock(mutex);
          wake.wait_until(lock, next, [&] { return stop; });
          if (stop) break;
          snapshot = shared;
        }
        next +=
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
        if (snapshot.wire.shape_mm.empty()) continue;
        const double stamp_s = gw::deploy::EpochSeconds();
        const auto t0 = Clock::now();
        renderer.Render(snapshot.wire.shape_mm, radius_mm, frame_seq, &image);
        tb::FluoroFrame frame;
        frame.frame_seq(frame_seq);
        frame.stamp_s(stamp_s);
        frame.width(static_cast<uint16_t>(image.cols));
        frame.height(static_cast<uint16_t>(image.rows));
        frame.format(tb::PIXEL_MONO8);
        frame.pixel_pitch_mm(pitch_mm);
        frame.pixels(std::vector<uint8_t>(image.data, image.data + image.total()));
        frames.Write(frame);
        render_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (truth.is_open()) {
          const auto& w = snapshot.wire;
          const std::string branch = w.tip_branch >= 0 ? vessel.branches()[w.tip_branch].name : "";
          truth << frame_seq << "," << std::fixed << stamp_s << "," << snapshot.wire_step << ","
                << w.inserted_mm << "," << w.rotation_rad << "," << w.tip_mm.x() << ","
                << w.tip_mm.y() << "," << w.tip_mm.z() << "," << branch << ","
                << w.max_contact_force_n << "," << w.signals.base_force_n << "\n";
          truth.flush();  // a killed twin keeps its record up to its last frame
        }
        if (frame_seq % report_every_frames == 0) {
          spdlog::info("frame {}: inserted {:.1f} mm, tip in {}, render p50 {:.1f} ms", frame_seq,
                       snapshot.wire.inserted_mm,
                       snapshot.wire.tip_branch >= 0
                           ? vessel.branches()[snapshot.wire.tip_branch].name
                           : std::string("(none)"),
                       gw::deploy::Quantile(render_ms, 0.5));
          render_ms.clear();  // the next line's median is of the frames since this one
        }
        ++frame_seq;
      }
    });

    auto stop_renderer = [&] {
      {
        std::lock_guard lock(mutex);
        stop = true;
      }
      wake.notify_all();
      renderer_thread.join();
    };
    const double seconds = cli.IsSet("seconds") ? cli.GetDouble("seconds") : -1;
    uint8_t buffer[512];
    uint64_t published_step = UINT64_MAX;
    try {
      while (!gw::deploy::ShutdownSignal::Requested() &&
             (seconds < 0 || now_ms() < seconds * 1000)) {
        const size_t n = port.Read(buffer, sizeof buffer, 1);
        if (n > 0) firmware.Receive(buffer, n, now_ms());
        firmware.Tick(now_ms());
        port.Write(firmware.TakeOutput());
        if (twin->wire_steps() != published_step) {
          published_step = twin->wire_steps();
          std::lock_guard lock(mutex);
          shared.wire_step = published_step;
          shared.wire = twin->wire();
        }
      }
    } catch (...) {
      stop_renderer();
      throw;
    }
    stop_renderer();
    spdlog::info("twin off ({} wire steps, {} device frames, {} watchdog stops, {} e-stops)",
                 twin->wire_steps(), firmware.counters().frames, firmware.counters().watchdog_stops,
                 firmware.counters().estops);
    return 0;
  });
}
