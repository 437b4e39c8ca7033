// gw-tracker as a researcher runs it on a recording: a folder of frames in, tracking.csv and
// overlay.avi out; bad recordings meet exit code 2 and a line that names the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "tests/support/child_process.h"
#include "tests/support/edited_config.h"
#include "tests/tracker/analytic_frames.h"

namespace {

namespace t = gw::testing;
using namespace std::chrono_literals;

std::string GwTracker() { return t::ExecutableDir() + "/gw-tracker"; }

// Frames of a wire advancing from the default config's insertion point (559.81, 749.34).
void WriteFrames(const std::string& dir, int count) {
  std::filesystem::create_directories(dir);
  const Eigen::Vector2d base(559.81, 762.5);
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector2d tip = base + Eigen::Vector2d(0.5 * k, -120 - 3.0 * k);
    const cv::Mat frame = gw::tracker::testing::RenderAnalytic(
        1024, 1024, {{{base, tip}, 2.225, 1.0}}, 0.8, 2.0, static_cast<uint64_t>(k));
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%03d.png", k);
    ASSERT_TRUE(cv::imwrite(dir + name, frame));
  }
}

TEST(GwTrackerCli, TracksAFolderOfFramesIntoCsvAndOverlayVideo) {
  const std::string dir = t::MakeTempDir("gw_tracker_cli");
  WriteFrames(dir + "/frames", 6);
  t::ChildProcess run({GwTracker(), "track", "--frames", dir + "/frames", "--out", dir + "/out",
                       "--log-level", "warn"},
                      dir + "/run.log");
  ASSERT_EQ(run.WaitExit(60s), 0) << run.Output();
  std::ifstream csv(dir + "/out/tracking.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(
      header.rfind("frame,tip_valid,confidence,tip_u_px,tip_v_px,tip_x_mm,tip_z_mm,x1_mm,z1_mm", 0),
      0u)
      << header;
  int rows = 0, valid = 0;
  while (std::getline(csv, row)) {
    ++rows;
    valid += row.rfind(std::to_string(rows - 1) + ",1,", 0) == 0;
  }
  EXPECT_EQ(rows, 6);
  EXPECT_EQ(valid, 6);
  EXPECT_GT(std::filesystem::file_size(dir + "/out/overlay.avi"), 10000u);
}

TEST(GwTrackerCli, BadRecordingsExitWithCodeTwoAndSayWhy) {
  const std::string dir = t::MakeTempDir("gw_tracker_cli_bad");
  std::filesystem::create_directories(dir + "/empty");
  WriteFrames(dir + "/mixed", 2);
  std::ofstream(dir + "/mixed/notes.txt") << "not a frame\n";
  std::filesystem::create_directories(dir + "/corrupt");
  std::ofstream(dir + "/corrupt/frame_000.png") << "truncated";
  WriteFrames(dir + "/sizes", 2);
  ASSERT_TRUE(
      cv::imwrite(dir + "/sizes/frame_002.png", cv::Mat(256, 256, CV_8UC1, cv::Scalar(90))));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {dir + "/sizes", "frame_002.png: a frame of another size than the first"},
      {dir + "/empty", "no image files in the folder"},
      {dir + "/mixed", "notes.txt: not an image file"},
      {dir + "/corrupt", "frame_000.png: cannot be decoded as an image"},
      {dir + "/missing.avi", "missing.avi: no such video file"},
  };
  for (const auto& [frames, message] : cases) {
    t::ChildProcess run({GwTracker(), "track", "--frames", frames, "--out", dir + "/out"},
                        dir + "/bad.log");
    EXPECT_EQ(run.WaitExit(60s), 2) << frames << "\n" << run.Output();
    EXPECT_NE(run.Output().find(message), std::string::npos) << run.Output();
  }
}

// With a vessel to back-project onto, the insertion pixel the tracker searches from must be
// where the imaging projects the vessel's insertion: a config kept from another detector is
// refused with both positions, not run to find no wire in any frame.
TEST(GwTrackerCli, AnInsertionPixelOffTheVesselsIsAConfigError) {
  const std::string dir = t::MakeTempDir("gw_tracker_cli_insertion");
  WriteFrames(dir + "/frames", 1);
  t::WriteDefaultConfigWith("tracker", "insertion_v_px: 749.34",
                            "insertion_v_px: 331.82",  // the 512 px detector's
                            dir + "/tracker.pbtxt");
  t::ChildProcess run({GwTracker(), "--config", dir + "/tracker.pbtxt", "run", "--frames",
                       dir + "/frames", "--domain", std::to_string(t::TestDomain())},
                      dir + "/run.log");
  EXPECT_EQ(run.WaitExit(60s), 2) << run.Output();
  EXPECT_NE(run.Output().find("insertion_u_px, insertion_v_px: (559.81, 331.82) is 417.5 px from "
                              "where the imaging projects the insertion of 'porcine_liver_v2', "
                              "(559.81, 749.34)"),
            std::string::npos)
      << run.Output();
}

TEST(GwTrackerCli, ATruncatedVideoKeepsWhatWasTrackedAndExitsWithCodeTwo) {
  const std::string dir = t::MakeTempDir("gw_tracker_cli_truncated");
  WriteFrames(dir + "/frames", 12);
  {
    cv::VideoWriter video(dir + "/whole.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 7.5,
                          cv::Size(1024, 1024), false);
    ASSERT_TRUE(video.isOpened());
    for (int k = 0; k < 12; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%03d.png", k);
      video.write(cv::imread(dir + "/frames" + name, cv::IMREAD_GRAYSCALE));
    }
  }
  // Cut the file at 60 %: the header still announces 12 frames.
  const auto size = std::filesystem::file_size(dir + "/whole.avi");
  std::filesystem::copy_file(dir + "/whole.avi", dir + "/cut.avi");
  std::filesystem::resize_file(dir + "/cut.avi", size * 6 / 10);
  t::ChildProcess run({GwTracker(), "track", "--frames", dir + "/cut.avi", "--out", dir + "/out"},
                      dir + "/run.log");
  EXPECT_EQ(run.WaitExit(60s), 2) << run.Output();
  EXPECT_NE(run.Output().find("of the 12 frames its header announces (truncated or damaged)"),
            std::string::npos)
      << run.Output();
  // The frames before the cut were tracked and written.
  std::ifstream csv(dir + "/out/tracking.csv");
  std::string row;
  int rows = -1;  // the header
  while (std::getline(csv, row)) ++rows;
  EXPECT_GE(rows, 3);
  EXPECT_LT(rows, 12);
}

}  // namespace
