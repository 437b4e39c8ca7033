// gw-twin: the digital twin bench. A simulated phantom (sim_core, the actor config's vessel,
// simulator and C-arm) behind the device protocol on a pseudo-terminal, so gw-manipulator's
// serial backend drives it exactly as it would drive hardware; and the synthetic fluoroscopy of
// it published as FluoroFrame at the task's control rate (7.5 Hz), for gw-tracker.
//
//   gw-twin [--gaps ideal|bench|FILE] [--path-file F] [--link PATH] [--run-dir D] [--seconds S]
//           [--domain N]
//
// --gaps chooses the sim-to-real gaps (idl/config/twin.proto; presets deploy/config/twin.pbtxt,
// the ideal twin, and twin_bench.pbtxt): the phantom, wire, C-arm, detector and device differ
// from the model the tracker registers and the policy trained on.
// The simulator's ground truth (tip, branch, inserted length, forces, entanglement) goes to the
// twin's log and to D/twin_truth.csv, one row per published frame, and every set-point the device
// receives (velocity frames, and a STOP as 0) to D/twin_device.csv (for the loop's latency);
// never onto the domain, where the policy could see them. Ends after --seconds or on SIGINT /
// SIGTERM; exit 0.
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
#include <random>
#include <thread>

#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/realtime_scheduling.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/sample_stats.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/dds/participant.h"
#include "manipulator_agent/device/device_firmware.h"
#include "manipulator_agent/device/pty_port.h"
#include "manipulator_agent/twin/twin_gaps.h"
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
  std::shared_ptr<const gw::sim::StepOutput> wire;  // immutable once published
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
  cli.AddFlag("gaps", "ideal|bench|FILE", "the sim-to-real gaps", "ideal");
  cli.AddFlag(
      "realtime-priority", "N",
      "SCHED_FIFO priority of the device loop alone (0: none); firmware has a CPU of its own",
      "30");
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
    gw::config::TwinConfig twin_config;
    const std::string gaps_name = cli.Get("gaps");
    const std::string gaps_file = gaps_name == "ideal" ? gw::deploy::DefaultConfigPath("twin")
                                  : gaps_name == "bench"
                                      ? gw::deploy::DefaultConfigPath("twin_bench")
                                      : gaps_name;
    gw::config::LoadConfigFile(gaps_file, &twin_config, [&](gw::config::ConfigChecker& c) {
      gw::manipulator::CheckTwinConfig(twin_config, c);
    });
    const gw::config::TwinGapsConfig& gaps = twin_config.gaps();
    // The model (what the tracker registers, what the policy trained on) and the phantom.
    const gw::sim::VesselSpec model_spec = gw::sim::LoadVesselSpec(config.task().vessel());
    const gw::sim::VesselTree model(model_spec);
    const gw::sim::VesselTree vessel(gw::manipulator::PhantomSpec(model_spec, gaps));
    const gw::config::SimConfig phantom_sim = gw::manipulator::PhantomSimConfig(config.sim(), gaps);
    const double period_s = 1.0 / config.task().control_frequency_hz();
    gw::manipulator::TwinSettings twin_settings;
    gw::manipulator::ApplyDeviceGaps(gaps, &twin_settings);
    // The device answers its host at once, whatever a simulator step costs (firmware does).
    twin_settings.wire_on_own_thread = true;
    twin_settings.wire_at_home_mm = config.sim().initial_inserted_length_mm();
    twin_settings.carriage.travel_max_mm =
        std::max(twin_settings.carriage.travel_max_mm, config.sim().max_inserted_length_mm());
    auto motion = std::make_unique<gw::manipulator::TwinMotionModel>(
        twin_settings, phantom_sim, vessel, period_s,
        gw::sim::ActionLimits{config.task().max_rotation_speed_rad_s(),
                              config.task().max_translation_speed_mm_s()});
    gw::manipulator::TwinMotionModel* twin = motion.get();
    gw::manipulator::FirmwareSettings firmware_settings;
    firmware_settings.force_sensor = true;
    const auto start = Clock::now();
    auto now_ms = [&] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count();
    };
    gw::manipulator::DeviceFirmware firmware(std::move(motion), firmware_settings, now_ms());
    gw::manipulator::PtyPort port(cli.IsSet("path-file") ? cli.Get("path-file") : "",
                                  cli.IsSet("link") ? cli.Get("link") : "");

    gw::dds::Participant participant(gw::dds::ParticipantOptionsFor(config.dds(), "twin"));
    auto frames = participant.MakeWriter<tb::FluoroFrame>();
    std::ofstream truth, device_log;
    if (cli.IsSet("run-dir")) {
      std::filesystem::create_directories(cli.Get("run-dir"));
      truth.open(cli.Get("run-dir") + "/twin_truth.csv");
      if (!truth) throw std::runtime_error(cli.Get("run-dir") + "/twin_truth.csv: cannot write");
      truth << "frame_seq,stamp_s,wire_step,inserted_mm,rotation_rad,tip_x_mm,tip_y_mm,tip_z_mm,"
               "tip_branch,max_contact_n,base_force_n,entangled,published_s\n";
      device_log.open(cli.Get("run-dir") + "/twin_device.csv");
      if (!device_log)
        throw std::runtime_error(cli.Get("run-dir") + "/twin_device.csv: cannot write");
      device_log << "received_s,translation_mm_s,rotation_rad_s\n";
    }
    spdlog::info("twin of {} ({} gaps, {}) on {}; FluoroFrame {}x{} every {:.3f} s on domain {}",
                 model.name(), twin_config.preset(), gaps_file, port.path(),
                 config.sim().imaging().width_px(), config.sim().imaging().height_px(), period_s,
                 participant.domain_id());

    // The renderer runs beside the device loop: a 1024 x 1024 frame takes longer than the
    // device may wait for an answer. It takes the newest wire the loop left it.
    std::mutex mutex;
    std::condition_variable wake;
    Snapshot shared;
    bool stop = false;
    std::thread renderer_thread([&] {
      // The phantom as the real C-arm images it: the registration the tracker uses is the
      // model's (CArmFromConfig of the model), the real C-arm stands off it by the gaps.
      gw::sim::FluoroscopyOptions imaging;
      imaging.photons_per_pixel *= gaps.photons_scale();
      const gw::sim::CArm real_carm(
          gw::manipulator::RealCArm(gw::sim::CArmFromConfig(config.sim().imaging(), model), gaps));
      const gw::sim::FluoroscopyRenderer renderer(vessel, real_carm, imaging);
      std::mt19937_64 jitter_rng(gaps.geometry().seed() + 1);
      std::normal_distribution<double> jitter_s(0.0, gaps.frame_jitter_s());
      const double radius_mm = twin->simulator().wire().outer_radius_mm;
      const float pitch_mm = static_cast<float>(config.sim().imaging().pixel_pitch_mm());
      uint64_t frame_seq = 0;
      const uint64_t report_every_frames =
          std::max<uint64_t>(1, static_cast<uint64_t>(std::lround(10.0 / period_s)));  // 10 s
      cv::Mat image;
      std::vector<double> render_ms;
      auto nominal = Clock::now();
      while (true) {
        Snapshot snapshot;
        // Frame-time jitter: each frame is taken off its nominal time (within half a period).
        const double off_s = gaps.frame_jitter_s() > 0
                                 ? std::clamp(jitter_s(jitter_rng), -0.5 * period_s, 0.5 * period_s)
                                 : 0.0;
        const auto next = nominal + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(off_s));
        {
          std::unique_lock lock(mutex);
          wake.wait_until(lock, next, [&] { return stop; });
          if (stop) break;
          snapshot = shared;
        }
        nominal +=
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
        if (!snapshot.wire || snapshot.wire->shape_mm.empty()) continue;
        const double stamp_s = gw::deploy::EpochSeconds();
        const auto t0 = Clock::now();
        renderer.Render(snapshot.wire->shape_mm, radius_mm, frame_seq, &image);
        tb::FluoroFrame frame;
        frame.frame_seq(frame_seq);
        frame.stamp_s(stamp_s);
        frame.width(static_cast<uint16_t>(image.cols));
        frame.height(static_cast<uint16_t>(image.rows));
        frame.format(tb::PIXEL_MONO8);
        frame.pixel_pitch_mm(pitch_mm);
        frame.pixels(std::vector<uint8_t>(image.data, image.data + image.total()));
        frames.Write(frame);
        const double published_s = gw::deploy::EpochSeconds();
        render_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (truth.is_open()) {
          const auto& w = *snapshot.wire;
          const std::string branch = w.tip_branch >= 0 ? vessel.branches()[w.tip_branch].name : "";
          truth << frame_seq << "," << std::fixed << stamp_s << "," << snapshot.wire_step << ","
                << w.inserted_mm << "," << w.rotation_rad << "," << w.tip_mm.x() << ","
                << w.tip_mm.y() << "," << w.tip_mm.z() << "," << branch << ","
                << w.max_contact_force_n << "," << w.signals.base_force_n << ","
                << (w.signals.entangled ? 1 : 0) << "," << published_s << "\n";
          truth.flush();  // a killed twin keeps its record up to its last frame
        }
        if (frame_seq % report_every_frames == 0) {
          spdlog::info("frame {}: inserted {:.1f} mm, tip in {}, render p50 {:.1f} ms", frame_seq,
                       snapshot.wire->inserted_mm,
                       snapshot.wire->tip_branch >= 0
                           ? vessel.branches()[snapshot.wire->tip_branch].name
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
    // Only the device loop (this thread, after every other thread was made): the renderer and
    // the simulator stay under the normal scheduler, and a loaded machine cannot make the
    // emulated firmware miss its host's deadlines, which real firmware never does.
    const gw::deploy::RealtimeResult realtime = gw::deploy::RequestRealtimeScheduling(
        static_cast<int>(cli.GetInt("realtime-priority", 0, 99)));
    if (!realtime.refused.empty())
      spdlog::warn("device loop real-time scheduling: {} refused{}", realtime.refused,
                   realtime.scheduled ? " (SCHED_FIFO granted)" : "");
    const double seconds = cli.IsSet("seconds") ? cli.GetDouble("seconds") : -1;
    uint8_t buffer[512];
    uint64_t published_step = UINT64_MAX;
    uint64_t logged_set_points = 0;
    try {
      while (!gw::deploy::ShutdownSignal::Requested() &&
             (seconds < 0 || now_ms() < seconds * 1000)) {
        const size_t n = port.Read(buffer, sizeof buffer, 1);
        if (n > 0) {
          firmware.Receive(buffer, n, now_ms());
          const uint64_t set_points = firmware.counters().velocities + firmware.counters().stops;
          if (device_log.is_open() && set_points != logged_set_points) {
            logged_set_points = set_points;
            const auto v = firmware.last_set_point();
            device_log << std::fixed << gw::deploy::EpochSeconds() << "," << v.translation_mm_s
                       << "," << v.rotation_rad_s << "\n";
            device_log.flush();
          }
        }
        firmware.Tick(now_ms());
        port.Write(firmware.TakeOutput());
        if (twin->wire_steps() != published_step) {
          // Pointers only under the lock: the renderer never holds it for long either.
          published_step = twin->wire_steps();
          std::shared_ptr<const gw::sim::StepOutput> wire = twin->wire();
          std::lock_guard lock(mutex);
          shared.wire_step = published_step;
          shared.wire.swap(wire);
        }
      }
    } catch (...) {
      stop_renderer();
      throw;
    }
    stop_renderer();
    spdlog::info(
        "twin off ({} wire steps, {} dropped behind, {} device frames, {} watchdog stops, {} "
        "e-stops)",
        twin->wire_steps(), twin->dropped_steps(), firmware.counters().frames,
        firmware.counters().watchdog_stops, firmware.counters().estops);
    return 0;
  });
}
