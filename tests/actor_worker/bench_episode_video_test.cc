// EpisodeVideo: a frame per record the bench still holds, the verdict held for a second at the
// end, a file per episode that OpenCV reads back; frames the bench no longer holds are counted.
#include "actor_worker/testbench/bench_episode_video.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/videoio.hpp>

#include "tests/sim_core/sim_fixtures.h"
#include "tests/support/child_process.h"

namespace gw::actor {
namespace {

// Holds a grey frame for every even frame_seq only.
class EvenFrames : public BenchIo {
 public:
  std::optional<TrackedFrame> NextFrame(std::chrono::milliseconds) override { return {}; }
  std::optional<BenchDeviceState> State() override { return {}; }
  void SendVelocity(double, double) override {}
  void SendHome() override {}
  bool CopyImage(uint64_t frame_seq, cv::Mat* image) override {
    if (frame_seq % 2 != 0) return false;
    *image = cv::Mat(256, 256, CV_8UC1, cv::Scalar(static_cast<double>(frame_seq % 200)));
    return true;
  }
};

// A 256 x 256 C-arm over a Y bifurcation, and a bench holding the even frames.
class EpisodeVideoTest : public ::testing::Test {
 protected:
  static gw::sim::CArm SmallCArm() {
    gw::sim::CArmGeometry g;
    g.width_px = g.height_px = 256;
    return gw::sim::CArm(g);
  }
  const gw::sim::VesselTree vessel{gw::sim::testing::YBifurcation(40)};
  const gw::sim::CArm carm = SmallCArm();
  EvenFrames io;
};

TEST_F(EpisodeVideoTest, AFramePerHeldRecordAndTheVerdictHeldForASecond) {
  const std::string dir = gw::testing::MakeTempDir("episode_video");
  {
    EpisodeVideo video(&io, carm, vessel, 7.5, 15);
    for (int episode = 0; episode < 2; ++episode) {
      video.Begin(dir + "/e" + std::to_string(episode) + ".avi", vessel.PointAlong(1, 10), "t");
      for (int k = 0; k < 10; ++k) {
        BenchStepRecord r;
        r.episode = episode;
        r.step = k;
        r.frame_seq = static_cast<uint64_t>(k);
        video.Add(r);
      }
      video.End(episode == 0 ? "success" : "timeout", episode == 0);
    }
    // Only failures wanted: a success's file is removed once it is closed.
    video.Begin(dir + "/dropped.avi", vessel.PointAlong(1, 10), "t");
    for (int k = 0; k < 4; ++k) {
      BenchStepRecord r;
      r.frame_seq = static_cast<uint64_t>(2 * k);
      video.Add(r);
    }
    video.End("success", true, /*keep=*/false);
  }  // the recorder's thread writes everything before it ends
  for (int episode = 0; episode < 2; ++episode) {
    cv::VideoCapture read(dir + "/e" + std::to_string(episode) + ".avi");
    ASSERT_TRUE(read.isOpened());
    EXPECT_EQ(read.get(cv::CAP_PROP_FRAME_COUNT), 5 + 7) << "5 held frames + 1 s of verdict";
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/dropped.avi"));
}

// The testbench logs the counts once the episodes are over; the encoder may still be behind
// then. After Finish() they are final and agree with the file, and nothing more is recorded.
TEST_F(EpisodeVideoTest, CountsAreFinalAfterFinish) {
  const std::string dir = gw::testing::MakeTempDir("episode_video_finish");
  EpisodeVideo video(&io, carm, vessel, 7.5, 15);
  video.Begin(dir + "/e.avi", vessel.PointAlong(1, 10), "t");
  for (int k = 0; k < 60; ++k) {  // held: the 30 even ones
    BenchStepRecord r;
    r.step = k;
    r.frame_seq = static_cast<uint64_t>(k);
    video.Add(r);
  }
  video.End("timeout", false);
  video.Finish();
  EXPECT_EQ(video.frames_written(), 30);
  EXPECT_EQ(video.frames_missing(), 30);
  cv::VideoCapture read(dir + "/e.avi");
  ASSERT_TRUE(read.isOpened());
  EXPECT_EQ(read.get(cv::CAP_PROP_FRAME_COUNT), 30 + 7);
  BenchStepRecord late;
  video.Add(late);
  EXPECT_EQ(video.frames_written() + video.frames_missing(), 60) << "recorded after Finish()";
}

}  // namespace
}  // namespace gw::actor
