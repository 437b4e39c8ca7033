// gw-tracker: the fluoroscopy tracker.
//
//   gw-tracker run [--config F] [--domain N] [--transport P] [--frames DIR|VIDEO | --camera N]
//                  [--vessel V] [--max-frames N]
//       the process (tracker/node/tracker_node.h): FluoroFrame from the domain (or the given
//       recording, replayed at source.frame_rate_hz, or a camera) to one TrackingPoints per
//       frame, back-projected onto the vessel when one is configured. SIGINT / SIGTERM stop it.
//   gw-tracker track --frames DIR|VIDEO [--config F] --out OUT
//       tracks every frame of a recording: OUT/tracking.csv (tracker/io/tracking_csv.h) and
//       OUT/overlay.avi (each frame with the tracked wire, its points and the tip; red with the
//       reason where the tip is not valid)
//   gw-tracker overlay --frame F.png --vessel V [--config F] --out O.png
//       the vessel tree projected by the config's C-arm (imaging) over a frame, and the
//       configured insertion point, to check the registration by eye
//
// Exit codes: 0 done, 1 a file could not be written or DDS failed, 2 a bad flag, config or input
// (an unreadable or empty frame folder, a frame the offline tracker refuses, named with the
// reason; the process never stops on a bad frame).
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/config/config_loader.h"
#include "sim_core/anatomy/vessel_file.h"
#include "sim_core/imaging/carm.h"
#include "tracker/core/frame_check.h"
#include "tracker/core/image_plane.h"
#include "tracker/core/tracker_config.h"
#include "tracker/core/wire_tracker.h"
#include "tracker/io/frame_source.h"
#include "tracker/io/overlay.h"
#include "tracker/io/tracking_csv.h"
#include "tracker/node/tracker_node.h"

namespace {

using gw::deploy::InputError;

gw::config::TrackerConfig LoadConfig(const gw::deploy::CommandLine& cli) {
  gw::config::TrackerConfig config;
  gw::config::LoadConfigFile(cli.Get("config"), &config, [&](gw::config::ConfigChecker& checker) {
    gw::tracker::CheckTrackerConfig(config, checker);
  });
  return config;
}

int Run(const gw::deploy::CommandLine& cli) {
  gw::tracker::TrackerNodeOptions options;
  gw::config::TrackerConfig& config = options.config;
  const auto checks = [&](gw::config::ConfigChecker& checker) {
    gw::tracker::CheckTrackerConfig(config, checker);
  };
  if (cli.IsSet("frames") && cli.IsSet("camera"))
    throw gw::deploy::UsageError("--frames and --camera exclude each other");
  const auto apply_flags = [&] {
    using Source = gw::config::FrameSourceConfig;
    if (cli.IsSet("frames")) {
      const std::string path = cli.Get("frames");
      std::error_code error;
      config.mutable_source()->set_kind(
          std::filesystem::is_directory(path, error) ? Source::IMAGE_FOLDER : Source::VIDEO_FILE);
      config.mutable_source()->set_path(path);
    }
    if (cli.IsSet("camera")) {
      config.mutable_source()->set_kind(Source::CAMERA);
      config.mutable_source()->set_camera_index(static_cast<int32_t>(cli.GetInt("camera", 0, 255)));
    }
    if (cli.IsSet("vessel")) config.set_vessel(cli.Get("vessel"));
  };
  if (gw::deploy::LoadProcessConfig(cli, "tracker", &config, checks, apply_flags) ==
      gw::deploy::ConfigAction::kPrinted) {
    return 0;
  }
  if (cli.IsSet("max-frames"))
    options.max_frames = static_cast<uint64_t>(cli.GetInt("max-frames", 1, INT64_MAX));
  options.stop_requested = [] { return gw::deploy::ShutdownSignal::Requested(); };
  try {
    gw::tracker::RunTrackerNode(options);
  } catch (const gw::tracker::FrameSourceError& e) {
    throw InputError(e.what());
  }
  return 0;
}

int Track(const gw::deploy::CommandLine& cli) {
  const gw::config::TrackerConfig config = LoadConfig(cli);
  if (!cli.IsSet("frames")) throw gw::deploy::UsageError("--frames is required");
  if (!cli.IsSet("out")) throw gw::deploy::UsageError("--out is required");
  std::unique_ptr<gw::tracker::FrameSource> source;
  try {
    source = gw::tracker::OpenFramesPath(cli.Get("frames"), config.source().frame_rate_hz());
  } catch (const gw::tracker::FrameSourceError& e) {
    throw InputError(e.what());
  }
  const std::filesystem::path out = cli.Get("out");
  std::filesystem::create_directories(out);
  gw::tracker::TrackingCsv csv((out / "tracking.csv").string(), config.num_points());
  cv::VideoWriter video;
  gw::tracker::WireTracker tracker(config);
  spdlog::info("tracking {}", source->Describe());

  uint64_t frames = 0, valid = 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  cv::Mat oriented;
  cv::Size frame_size;  // of the first frame: the overlay video and the geometry are for it
  while (true) {
    std::optional<gw::tracker::SourceFrame> frame;
    try {
      frame = source->Next();
    } catch (const gw::tracker::FrameSourceError& e) {
      // What was tracked before the damage stays written.
      csv.Close();
      video.release();
      throw InputError(std::string(e.what()) + "; the " + std::to_string(frames) +
                       " frames before it are in " + out.string());
    }
    if (!frame) break;
    const std::string which =
        frame->name.empty() ? "frame " + std::to_string(frame->index) : frame->name;
    try {
      gw::tracker::CheckFrame(frame->image, config.limits());
    } catch (const gw::tracker::FrameError& e) {
      throw InputError(cli.Get("frames") + ": " + which + ": " + e.what());
    }
    gw::tracker::OrientFrame(frame->image, config.orientation(), &oriented);
    if (frames == 0) frame_size = oriented.size();
    if (oriented.size() != frame_size) {
      throw InputError(cli.Get("frames") + ": " + which +
                       ": a frame of another size than the first");
    }
    const gw::tracker::TrackResult& result = tracker.Track(oriented);
    csv.Write(frame->index, result);
    valid += result.tip_valid ? 1 : 0;
    ++frames;
    const cv::Mat picture = gw::tracker::DrawTracking(oriented, result, tracker.plane());
    if (!video.isOpened()) {
      const std::string path = (out / "overlay.avi").string();
      video.open(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), config.source().frame_rate_hz(),
                 picture.size(), true);
      if (!video.isOpened()) throw std::runtime_error(path + ": cannot write");
    }
    video.write(picture);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_report > std::chrono::seconds(5)) {
      spdlog::info("{} frames, tip valid in {:.1f} %, {:.0f} frames/s", frames,
                   100.0 * valid / frames,
                   frames / std::chrono::duration<double>(now - start).count());
      last_report = now;
    }
  }
  csv.Close();
  if (frames == 0) throw InputError(cli.Get("frames") + ": no frames could be read");
  spdlog::info("{} frames, tip valid in {:.1f} %: {}", frames, 100.0 * valid / frames,
               out.string());
  return 0;
}

int Overlay(const gw::deploy::CommandLine& cli) {
  const gw::config::TrackerConfig config = LoadConfig(cli);
  if (!cli.IsSet("frame") || !cli.IsSet("vessel") || !cli.IsSet("out"))
    throw gw::deploy::UsageError("--frame, --vessel and --out are required");
  cv::Mat raw = cv::imread(cli.Get("frame"), cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (raw.empty()) throw InputError(cli.Get("frame") + ": cannot be read as an image");
  try {
    gw::tracker::CheckFrame(raw, config.limits());
  } catch (const gw::tracker::FrameError& e) {
    throw InputError(cli.Get("frame") + ": " + e.what());
  }
  cv::Mat frame;
  gw::tracker::OrientFrame(raw, config.orientation(), &frame);
  const gw::sim::VesselTree vessel(gw::sim::LoadVesselSpec(cli.Get("vessel")));
  const gw::sim::CArm carm(gw::sim::CArmFromConfig(config.imaging(), vessel));
  cv::Mat picture = gw::tracker::ToColour(frame);
  for (const auto& segment : vessel.segments()) {
    // Each segment's axis and its two walls, as the C-arm projects them.
    const Eigen::Vector2d a = carm.ToPixel(segment.a_mm), b = carm.ToPixel(segment.b_mm);
    gw::tracker::DrawPolyline({a, b}, cv::Scalar(255, 200, 0), 1, &picture);
    const Eigen::Vector2d d =
        (b - a).norm() > 0 ? Eigen::Vector2d((b - a).normalized()) : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d n(-d.y(), d.x());
    const double px_per_mm = carm.MagnificationAt(segment.a_mm) / carm.geometry().pixel_pitch_mm;
    for (double side : {-1.0, 1.0}) {
      gw::tracker::DrawPolyline(
          {a + side * segment.ra_mm * px_per_mm * n, b + side * segment.rb_mm * px_per_mm * n},
          cv::Scalar(0, 140, 255), 1, &picture);
    }
  }
  // The configured insertion pixel (a cross) and the vessel's, as the C-arm projects it (a
  // circle): they should coincide.
  cv::drawMarker(picture,
                 cv::Point(static_cast<int>(config.insertion_u_px()),
                           static_cast<int>(config.insertion_v_px())),
                 cv::Scalar(230, 160, 40), cv::MARKER_TILTED_CROSS, 10, 1);
  const Eigen::Vector2d insertion = carm.ToPixel(vessel.insertion().point_mm);
  cv::circle(picture, cv::Point(static_cast<int>(insertion.x()), static_cast<int>(insertion.y())),
             6, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
  if (!cv::imwrite(cli.Get("out"), picture))
    throw std::runtime_error(cli.Get("out") + ": cannot write");
  spdlog::info(
      "vessel insertion at pixel ({:.1f}, {:.1f}); config insertion_u/v_px ({:.1f}, {:.1f})",
      insertion.x(), insertion.y(), config.insertion_u_px(), config.insertion_v_px());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-tracker", "Tracks the guidewire in fluoroscopy frames.");
  cli.AddFlag("config", "FILE", "tracker config", gw::deploy::DefaultConfigPath("tracker"));
  cli.AddFlag("log-level", "LEVEL", std::string(gw::deploy::kLogLevels), "info");
  gw::deploy::CommandLine& run = cli.AddSubcommand(
      "run", "The tracker process: frames in, TrackingPoints out on the DDS domain.");
  gw::deploy::AddDomainFlags(run);
  run.AddFlag("frames", "DIR|VIDEO", "track a recording instead of the FluoroFrame topic");
  run.AddFlag("camera", "N", "track camera N instead of the FluoroFrame topic");
  run.AddFlag("vessel", "NAME|FILE", "back-project onto this vessel (overrides vessel)");
  run.AddFlag("max-frames", "N", "stop after N frames");
  gw::deploy::CommandLine& track =
      cli.AddSubcommand("track", "Tracks a recording: OUT/tracking.csv and OUT/overlay.avi.");
  track.AddFlag("frames", "DIR|VIDEO", "a folder of images (name order) or a video file");
  track.AddFlag("out", "DIR", "output folder");
  gw::deploy::CommandLine& overlay =
      cli.AddSubcommand("overlay", "Draws the registered vessel tree over a frame.");
  overlay.AddFlag("frame", "FILE", "an image");
  overlay.AddFlag("vessel", "NAME|FILE", "porcine_liver_v1, porcine_liver_v2 or a JSON file");
  overlay.AddFlag("out", "PNG", "the picture to write");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-tracker", -1, cli.Get("log-level"));
    if (cli.subcommand() == "run") {
      gw::deploy::ShutdownSignal::Install();
      return Run(run);
    }
    if (cli.subcommand() == "track") return Track(track);
    return Overlay(overlay);
  });
}
