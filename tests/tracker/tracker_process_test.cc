// gw-tracker run, the process, on loopback DDS: FluoroFrame samples in, one TrackingPoints per
// frame out. Good frames of the default vessel get tracked, back-projected points; every kind of
// bad frame gets tip_valid = false with its reason and no points, and the process goes on.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "deploy/runtime/process_config.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "idl/dds/participant.h"
#include "sim_core/anatomy/vessel_file.h"
#include "tests/support/child_process.h"
#include "tests/support/test_participant.h"
#include "tests/tracker/analytic_frames.h"
#include "tests/tracker/fluoro_samples.h"
#include "tracker/synthetic/simulated_sequence.h"

namespace {

namespace t = gw::testing;
using namespace std::chrono_literals;
using gw::tb::v2::FluoroFrame;
using gw::tb::v2::TrackingPoints;

std::string GwTracker() { return t::ExecutableDir() + "/gw-tracker"; }

// Frames of a straight push on the default vessel in the default C-arm (what the default
// tracker config is registered for).
std::vector<cv::Mat> DefaultVesselFrames(int count) {
  gw::config::ActorWorkerConfig actor;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("actor_worker"), &actor);
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel(actor.task().vessel());
  const gw::sim::CArm carm(gw::sim::CArmFromConfig(actor.sim().imaging(), vessel));
  const gw::sim::ActionLimits limits{actor.task().max_rotation_speed_rad_s(),
                                     actor.task().max_translation_speed_mm_s()};
  const auto episode =
      gw::tracker::SimulateEpisode(actor.sim(), vessel, 1.0 / actor.task().control_frequency_hz(),
                                   limits, gw::tracker::Manoeuvre::kStraightPush, count, 5);
  const gw::sim::FluoroscopyRenderer renderer(vessel, carm, gw::sim::FluoroscopyOptions{});
  std::vector<cv::Mat> frames;
  for (int k = 0; k < count; ++k) frames.push_back(gw::tracker::RenderStep(episode, renderer, k));
  return frames;
}

class TrackerProcess : public ::testing::Test {
 protected:
  TrackerProcess()
      : participant_(t::TestParticipantOptions("tracker_process_test")),
        frames_(participant_.MakeWriter<FluoroFrame>()),
        points_(participant_.MakeReader<TrackingPoints>()) {}

  // Sends one frame and waits for the TrackingPoints of its frame_seq (older ones are skipped).
  std::optional<TrackingPoints> Exchange(const FluoroFrame& frame) {
    // Best effort: a frame lost on the way is sent again (the tracker answers each it gets).
    for (int attempt = 0; attempt < 3; ++attempt) {
      frames_.Write(frame);
      const auto deadline = std::chrono::steady_clock::now() + 5s;
      while (std::chrono::steady_clock::now() < deadline) {
        auto sample = points_.WaitTakeNext(500ms);
        if (sample && sample->frame_seq() == frame.frame_seq()) return sample;
      }
    }
    return std::nullopt;
  }

  gw::dds::Participant participant_;
  gw::dds::Writer<FluoroFrame> frames_;
  gw::dds::Reader<TrackingPoints> points_;
};

TEST_F(TrackerProcess, PublishesOnePointSetPerFrameAndRefusesBadFramesWithTheirReason) {
  const std::string dir = t::MakeTempDir("tracker_process");
  t::ChildProcess tracker(
      {GwTracker(), "run", "--domain", std::to_string(t::TestDomain()), "--log-level", "info"},
      dir + "/tracker.log");
  ASSERT_TRUE(frames_.WaitForMatchedReaders(1, 20s)) << tracker.Output();
  ASSERT_TRUE(points_.WaitForMatchedWriters(1, 20s)) << tracker.Output();

  uint64_t seq = 100;
  const std::vector<cv::Mat> good = DefaultVesselFrames(8);
  for (const cv::Mat& image : good) {
    const auto points = Exchange(gw::tracker::testing::ToFluoroFrame(image, ++seq, 1.7e9, 0.3f));
    ASSERT_TRUE(points) << "frame " << seq << "\n" << tracker.Output();
    EXPECT_TRUE(points->tip_valid()) << points->reason();
    EXPECT_TRUE(points->reason().empty());
    EXPECT_EQ(points->stamp_s(), 1.7e9);
    EXPECT_FLOAT_EQ(points->spacing_mm(), 1.0f);
    // The default config: 5 points tip first, back-projected onto the default vessel.
    EXPECT_EQ(points->points_image_mm().size(), 10u);
    EXPECT_EQ(points->points_world_mm().size(), 15u);
    EXPECT_FALSE(points->tip_branch().empty());
  }

  struct Bad {
    std::string what;
    FluoroFrame frame;
    std::string reason;  // a part of the published reason
  };
  auto frame_of = [&](const cv::Mat& image) {
    return gw::tracker::testing::ToFluoroFrame(image, 0, 1.7e9, 0.3f);
  };
  std::vector<Bad> bad;
  {
    FluoroFrame f = frame_of(good[0]);
    f.pixels().resize(1000);
    bad.push_back({"short payload", f, "1000 bytes"});
    f = frame_of(good[0]);
    f.pixels().push_back(0);
    bad.push_back({"long payload", f, std::to_string(good[0].total() + 1) + " bytes"});
    f = frame_of(good[0]);
    f.format(static_cast<gw::tb::v2::PixelFormat>(7));
    bad.push_back({"unknown format", f, "pixel format"});
    f = frame_of(good[0]);
    f.pixel_pitch_mm(0.2f);
    bad.push_back({"another pixel pitch", f, "pixel_pitch_mm"});
    f = frame_of(cv::Mat(1, 1, CV_8UC1, cv::Scalar(100)));
    bad.push_back({"1 x 1", f, "1 x 1"});
    f = frame_of(cv::Mat(16, 2100, CV_8UC1, cv::Scalar(100)));
    bad.push_back({"wider than the limit", f, "2100"});
    f = frame_of(cv::Mat());
    bad.push_back({"empty", f, "empty"});
    f = frame_of(cv::Mat(256, 256, CV_8UC1, cv::Scalar(120)));
    bad.push_back({"another size", f, "expected 1024 x 1024"});
    bad.push_back({"all white", frame_of(cv::Mat(1024, 1024, CV_8UC1, cv::Scalar(255))), ""});
    bad.push_back({"all black", frame_of(cv::Mat(1024, 1024, CV_8UC1, cv::Scalar(0))), ""});
    cv::Mat full_range(1024, 1024, CV_16UC1);
    cv::randu(full_range, 0, 65536);
    bad.push_back({"16-bit full range noise", frame_of(full_range), ""});
  }
  for (Bad& b : bad) {
    b.frame.frame_seq(++seq);
    const auto points = Exchange(b.frame);
    ASSERT_TRUE(points) << b.what << "\n" << tracker.Output();
    EXPECT_FALSE(points->tip_valid()) << b.what;
    EXPECT_FALSE(points->reason().empty()) << b.what;
    EXPECT_NE(points->reason().find(b.reason), std::string::npos)
        << b.what << ": " << points->reason();
    EXPECT_TRUE(points->points_image_mm().empty()) << b.what;
    EXPECT_TRUE(points->points_world_mm().empty()) << b.what;
    EXPECT_TRUE(points->tip_branch().empty()) << b.what;
  }
  // Still tracking after all of it.
  const auto points =
      Exchange(gw::tracker::testing::ToFluoroFrame(good.back(), ++seq, 1.7e9, 0.3f));
  ASSERT_TRUE(points);
  EXPECT_TRUE(points->tip_valid()) << points->reason();

  tracker.Signal(SIGTERM);
  EXPECT_EQ(tracker.WaitExit(20s), 0) << tracker.Output();
  const std::string log = tracker.Output();
  EXPECT_NE(log.find("published with tip_valid = false"), std::string::npos) << log;
  EXPECT_NE(log.find("back-projected onto porcine_liver_v2"), std::string::npos) << log;
}

TEST_F(TrackerProcess, ReplaysARecordingAtItsFrameRateAndEnds) {
  const std::string dir = t::MakeTempDir("tracker_process_replay");
  std::filesystem::create_directories(dir + "/frames");
  const std::vector<cv::Mat> good = DefaultVesselFrames(6);
  for (size_t k = 0; k < good.size(); ++k)
    ASSERT_TRUE(cv::imwrite(dir + "/frames/frame_" + std::to_string(k) + ".png", good[k]));
  t::ChildProcess tracker({GwTracker(), "run", "--domain", std::to_string(t::TestDomain()),
                           "--frames", dir + "/frames", "--log-level", "info"},
                          dir + "/tracker.log");
  std::vector<TrackingPoints> received;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  // Until all came, or the replay has ended and its last sample had time to arrive.
  std::optional<std::chrono::steady_clock::time_point> ended_at;
  while (received.size() < good.size() && std::chrono::steady_clock::now() < deadline &&
         !(ended_at && std::chrono::steady_clock::now() > *ended_at + 500ms)) {
    if (auto sample = points_.WaitTakeNext(200ms)) received.push_back(*sample);
    if (!ended_at && tracker.Output().find("stopped after") != std::string::npos)
      ended_at = std::chrono::steady_clock::now();
  }
  // A replay waits for its reader, then plays every frame once, in order: its own summary says
  // what it played. TrackingPoints is best effort with a 100 ms lifespan (a stale tip must never
  // drive the wire), so on a loaded machine a sample can be lost on the way (one of six was, in
  // a parallel ctest); what arrives comes in order, once each, with a valid tip.
  EXPECT_EQ(tracker.WaitExit(20s), 0) << tracker.Output();
  EXPECT_NE(tracker.Output().find("(6 images)"), std::string::npos) << tracker.Output();
  EXPECT_NE(tracker.Output().find("stopped after 6 frames: tip valid in 6, 0 refused"),
            std::string::npos)
      << tracker.Output();
  ASSERT_FALSE(received.empty()) << tracker.Output();
  for (size_t k = 0; k < received.size(); ++k) {
    EXPECT_LT(received[k].frame_seq(), good.size());
    if (k > 0) {
      EXPECT_GT(received[k].frame_seq(), received[k - 1].frame_seq());
    }
    EXPECT_TRUE(received[k].tip_valid()) << received[k].reason();
  }
}

TEST(TrackerProcessFlags, PrintConfigShowsTheFlagsApplied) {
  const std::string dir = t::MakeTempDir("tracker_process_flags");
  std::filesystem::create_directories(dir + "/frames");
  t::ChildProcess print({GwTracker(), "run", "--frames", dir + "/frames", "--print-config"},
                        dir + "/print.log");
  ASSERT_EQ(print.WaitExit(20s), 0) << print.Output();
  EXPECT_NE(print.Output().find("kind: IMAGE_FOLDER"), std::string::npos) << print.Output();
  EXPECT_NE(print.Output().find("path: \"" + dir + "/frames\""), std::string::npos)
      << print.Output();
  t::ChildProcess both({GwTracker(), "run", "--frames", dir + "/frames", "--camera", "0"},
                       dir + "/both.log");
  EXPECT_EQ(both.WaitExit(20s), 2);
  EXPECT_NE(both.Output().find("--frames and --camera exclude each other"), std::string::npos);
  t::ChildProcess missing({GwTracker(), "run", "--frames", dir + "/nothing.avi"},
                          dir + "/missing.log");
  EXPECT_EQ(missing.WaitExit(20s), 2);
  EXPECT_NE(missing.Output().find("nothing.avi: no such video file"), std::string::npos)
      << missing.Output();
}

}  // namespace
