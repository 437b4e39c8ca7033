// Bad frames meet a FrameError that says what was wrong, and nothing a frame holds crashes or
// hangs the pipeline: a seeded run throws thousands of random frames and payloads at both.
#include "tracker/core/frame_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "deploy/runtime/process_config.h"
#include "idl/config/config_loader.h"
#include "tracker/core/wire_tracker.h"

namespace gw::tracker {
namespace {

gw::config::TrackerConfig Config() {
  gw::config::TrackerConfig config;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("tracker"), &config);
  return config;
}

std::string ErrorOf(int width, int height, int format, size_t bytes) {
  const std::vector<uint8_t> payload(bytes, 7);
  try {
    DecodeRawFrame(width, height, format, payload.data(), payload.size(), Config().limits());
  } catch (const FrameError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(FrameCheck, RawPayloadsAreCheckedBeforeUse) {
  EXPECT_EQ(ErrorOf(0, 0, kPixelMono8, 0), "empty frame (0 x 0)");
  EXPECT_EQ(ErrorOf(64, 64, kPixelMono8, 64 * 64 - 1),
            "payload of 4095 bytes for a 64 x 64 frame of 1 byte(s) per pixel, which needs 4096");
  EXPECT_EQ(ErrorOf(64, 64, kPixelMono16, 64 * 64 * 2 + 3),
            "payload of 8195 bytes for a 64 x 64 frame of 2 byte(s) per pixel, which needs 8192");
  EXPECT_EQ(ErrorOf(64, 64, 7, 64 * 64), "unknown pixel format 7 (known: 0 = MONO8, 1 = MONO16)");
  EXPECT_EQ(ErrorOf(1, 1, kPixelMono8, 1), "frame of 1 x 1 px is below the minimum of 16 x 16");
  EXPECT_EQ(ErrorOf(4096, 16, kPixelMono8, 4096 * 16),
            "frame of 4096 x 16 px exceeds the limit of 2048 x 2048");
  EXPECT_EQ(ErrorOf(64, 32, kPixelMono8, 64 * 32), "(accepted)");
}

TEST(FrameCheck, SixteenBitPayloadsAreLittleEndian) {
  std::vector<uint8_t> payload(16 * 16 * 2, 0);
  payload[0] = 0x34;
  payload[1] = 0x12;
  const cv::Mat frame =
      DecodeRawFrame(16, 16, kPixelMono16, payload.data(), payload.size(), Config().limits());
  ASSERT_EQ(frame.type(), CV_16UC1);
  EXPECT_EQ(frame.at<uint16_t>(0, 0), 0x1234);
}

TEST(FrameCheck, ImagesOfOtherTypesAreRefused) {
  EXPECT_THROW(CheckFrame(cv::Mat(), Config().limits()), FrameError);
  EXPECT_THROW(CheckFrame(cv::Mat(64, 64, CV_8UC3), Config().limits()), FrameError);
  EXPECT_THROW(CheckFrame(cv::Mat(64, 64, CV_32F), Config().limits()), FrameError);
  EXPECT_NO_THROW(CheckFrame(cv::Mat(64, 64, CV_16UC1), Config().limits()));
}

// Whatever a frame holds, Track returns, and a valid tip comes with finite points inside
// the image.
TEST(FrameCheck, RandomFramesAndPayloadsNeverBreakTheDecoderOrThePipeline) {
  std::mt19937_64 rng(20261217);
  auto config = Config();
  int tracked = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int width = static_cast<int>(rng() % 100), height = static_cast<int>(rng() % 100);
    const int format = static_cast<int>(rng() % 4) - 1;  // -1..2: two of them unknown
    const size_t bytes_per_pixel = format == kPixelMono16 ? 2 : 1;
    size_t bytes = static_cast<size_t>(width) * static_cast<size_t>(height) * bytes_per_pixel;
    if (rng() % 4 == 0) bytes = rng() % 20000;  // a payload of the wrong length
    std::vector<uint8_t> payload(bytes);
    const int kind = static_cast<int>(rng() % 4);
    for (size_t i = 0; i < bytes; ++i) {
      payload[i] = kind == 0   ? static_cast<uint8_t>(rng())
                   : kind == 1 ? 0
                   : kind == 2 ? 255
                               : static_cast<uint8_t>((i / 7) % 2 ? 250 : 20);  // stripes
    }
    cv::Mat frame;
    try {
      frame =
          DecodeRawFrame(width, height, format, payload.data(), payload.size(), config.limits());
    } catch (const FrameError&) {
      ++refused;
      continue;
    }
    config.set_insertion_u_px(static_cast<double>(rng() % 120));
    config.set_insertion_v_px(static_cast<double>(rng() % 120));
    WireTracker tracker(config);
    const TrackResult& result = tracker.Track(frame);
    ++tracked;
    if (result.tip_valid) {
      ASSERT_FALSE(result.points_mm.empty());
      for (const auto& p : result.points_mm) ASSERT_TRUE(p.allFinite());
      ASSERT_GE(result.tip_px.x(), 0);
      ASSERT_LE(result.tip_px.x(), width);
    } else {
      ASSERT_TRUE(result.points_mm.empty());
      ASSERT_FALSE(result.reason.empty());
    }
  }
  // Both paths ran often enough to mean something.
  EXPECT_GT(tracked, 500);
  EXPECT_GT(refused, 500);
}

}  // namespace
}  // namespace gw::tracker
