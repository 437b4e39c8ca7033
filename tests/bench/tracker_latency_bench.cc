// tracker_latency_bench: frame in -> TrackingPoints out, over loopback DDS, with the tracker
// process a user runs (`gw-tracker run`, default config: the default vessel's back-projection
// included) in its own process. Frames are a simulated random episode on the default vessel in
// the default C-arm (512 x 512 by default), rendered beforehand and published as FluoroFrame
// at --rate-hz, each stamped with the wall clock when it is written; the latency of a frame is
// the wall clock when its TrackingPoints arrives minus that stamp (one host, one clock).
// Prints one JSON object; progress goes to stderr.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>
#include <vector>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/sample_stats.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "idl/dds/participant.h"
#include "sim_core/anatomy/vessel_file.h"
#include "tests/support/child_process.h"
#include "tests/tracker/fluoro_samples.h"
#include "tracker/synthetic/simulated_sequence.h"

namespace {

namespace t = gw::testing;
using Clock = std::chrono::steady_clock;

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("tracker_latency_bench",
                              "Frame in -> TrackingPoints out over loopback DDS.");
  cli.AddFlag("domain", "N", "DDS domain id", "78");
  cli.AddFlag("transport", "PROFILE", "transport profile of both processes", "loopback");
  cli.AddFlag("frames", "N", "frames measured (after 10 warm-up frames)", "200");
  cli.AddFlag("rate-hz", "HZ", "frames per second published", "15");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    const int domain = static_cast<int>(cli.GetInt("domain", 0, gw::dds::kMaxDomainId));
    const int measured = static_cast<int>(cli.GetInt("frames", 10, 100000));
    const double rate_hz = cli.GetDouble("rate-hz");
    if (!(rate_hz > 0)) throw gw::deploy::UsageError("--rate-hz must be > 0");
    constexpr int kWarmUp = 10;

    gw::config::ActorWorkerConfig actor;
    gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("actor_worker"), &actor);
    const gw::sim::VesselTree vessel = gw::sim::LoadVessel(actor.task().vessel());
    const gw::sim::CArm carm(gw::sim::CArmFromConfig(actor.sim().imaging(), vessel));
    const gw::sim::ActionLimits limits{actor.task().max_rotation_speed_rad_s(),
                                       actor.task().max_translation_speed_mm_s()};
    std::fprintf(stderr, "[tracker_latency_bench] simulating and rendering %d frames\n",
                 kWarmUp + measured);
    const auto episode = gw::tracker::SimulateEpisode(
        actor.sim(), vessel, 1.0 / actor.task().control_frequency_hz(), limits,
        gw::tracker::Manoeuvre::kRandom, kWarmUp + measured, 11);
    const gw::sim::FluoroscopyRenderer renderer(vessel, carm, gw::sim::FluoroscopyOptions{});
    std::vector<gw::tb::v2::FluoroFrame> frames;
    for (int k = 0; k < kWarmUp + measured; ++k) {
      frames.push_back(gw::tracker::testing::ToFluoroFrame(
          gw::tracker::RenderStep(episode, renderer, static_cast<size_t>(k)),
          static_cast<uint64_t>(k), 0.0, static_cast<float>(carm.geometry().pixel_pitch_mm)));
    }

    const std::string dir = t::MakeTempDir("tracker_latency_bench");
    t::ChildProcess tracker(
        {t::ExecutableDir() + "/gw-tracker", "run", "--domain", std::to_string(domain),
         "--transport", cli.Get("transport"), "--log-level", "warn"},
        dir + "/tracker.log");
    gw::dds::ParticipantOptions po;
    po.domain_id = static_cast<uint32_t>(domain);
    po.profile = cli.Get("transport");
    po.name = "tracker_latency_bench";
    gw::dds::Participant participant(po);
    auto writer = participant.MakeWriter<gw::tb::v2::FluoroFrame>();
    auto reader = participant.MakeReader<gw::tb::v2::TrackingPoints>();
    if (!writer.WaitForMatchedReaders(1, std::chrono::seconds(30)) ||
        !reader.WaitForMatchedWriters(1, std::chrono::seconds(30))) {
      throw std::runtime_error("gw-tracker did not join the domain:\n" + tracker.Output());
    }

    std::vector<double> latency_ms;
    int answered = 0, valid = 0;
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    auto next = Clock::now();
    for (size_t k = 0; k < frames.size(); ++k) {
      gw::tb::v2::FluoroFrame& frame = frames[k];
      std::this_thread::sleep_until(next);
      next += period;
      frame.stamp_s(gw::deploy::EpochSeconds());
      writer.Write(frame);
      // Its answer, until the next frame is due (older answers are not waited for).
      while (Clock::now() < next) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now());
        auto points = reader.WaitTakeNext(std::max(left, std::chrono::milliseconds(1)));
        if (!points || points->frame_seq() != frame.frame_seq()) continue;
        const double ms = 1000.0 * (gw::deploy::EpochSeconds() - points->stamp_s());
        if (static_cast<int>(k) >= kWarmUp) {
          latency_ms.push_back(ms);
          ++answered;
          valid += points->tip_valid() ? 1 : 0;
        }
        break;
      }
      if ((k + 1) % 50 == 0) {
        std::fprintf(stderr, "[tracker_latency_bench] %zu / %zu frames, p50 %.1f ms so far\n",
                     k + 1, frames.size(), gw::deploy::Quantile(latency_ms, 0.5));
      }
    }
    tracker.Signal(SIGTERM);
    tracker.WaitExit(std::chrono::seconds(10));
    char json[512];
    std::snprintf(json, sizeof json,
                  "{\"benchmark\": \"tracker_latency_bench\", \"transport\": \"%s\", "
                  "\"frame_px\": \"%dx%d\", \"rate_hz\": %.1f, \"frames\": %d, \"answered\": %d, "
                  "\"tip_valid\": %d, \"latency_ms_p50\": %.2f, \"latency_ms_p90\": %.2f, "
                  "\"latency_ms_p99\": %.2f, \"latency_ms_max\": %.2f}\n",
                  cli.Get("transport").c_str(), carm.geometry().width_px, carm.geometry().height_px,
                  rate_hz, measured, answered, valid, gw::deploy::Quantile(latency_ms, 0.5),
                  gw::deploy::Quantile(latency_ms, 0.9), gw::deploy::Quantile(latency_ms, 0.99),
                  gw::deploy::Quantile(latency_ms, 1.0));
    std::cout << json;
    return 0;
  });
}
