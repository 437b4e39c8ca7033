// The tracker against closed forms: straight and curved wires and a wire crossing a vessel,
// drawn analytically (analytic_frames.h), must be tracked to sub-pixel accuracy with the tip
// where it is; frames without a wire, with the tip outside the view, or flat, give no tip.
#include "tracker/core/wire_tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "deploy/runtime/process_config.h"
#include "idl/config/config_loader.h"
#include "tests/tracker/analytic_frames.h"
#include "tracker/core/tracker_config.h"

namespace gw::tracker {
namespace {

using Eigen::Vector2d;
using testing::RenderAnalytic;
using testing::Tube;

constexpr double kPi = 3.14159265358979323846;

// The default config with the insertion at (256.5, 470.5).
gw::config::TrackerConfig Config() {
  gw::config::TrackerConfig config;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("tracker"), &config);
  config.set_insertion_u_px(256.5);
  config.set_insertion_v_px(470.5);
  return config;
}

// 4.45 px wide like the default 0.89 mm wire at 0.2 mm per pixel.
constexpr double kWireRadiusPx = 2.225;

double MmPerPx(const gw::config::TrackerConfig& c) {
  return c.pixel_pitch_mm() / c.magnification();
}

// The wire's points must lie on the drawn centreline, every spacing apart from the tip.
void ExpectPointsOnCentreline(const TrackResult& result, const ImagePlane& plane,
                              const std::vector<Vector2d>& centreline_px, double tolerance_px) {
  for (const auto& p_mm : result.points_mm) {
    EXPECT_LT(testing::DistanceToPolyline(plane.ToPixel(p_mm), centreline_px), tolerance_px)
        << "point " << p_mm.transpose() << " mm";
  }
}

TEST(WireTracker, StraightWireToSubPixelWithTheTipWhereItIs) {
  const auto config = Config();
  for (double angle_deg : {0.0, 17.0, 45.0, -30.0}) {
    const double a = angle_deg * kPi / 180;
    const Vector2d base(256.5, 490.5), tip = base + 260 * Vector2d(std::sin(a), -std::cos(a));
    const std::vector<Vector2d> line = {base, tip};
    const cv::Mat frame = RenderAnalytic(512, 512, {{line, kWireRadiusPx, 1.0}}, 0.8, 2.0, 1);
    WireTracker tracker(config);
    const TrackResult& result = tracker.Track(frame);
    ASSERT_TRUE(result.tip_valid) << angle_deg << " deg: " << result.reason;
    EXPECT_LT((result.tip_px - tip).norm(), 0.5)
        << angle_deg << " deg: tip at " << result.tip_px.transpose();
    ASSERT_EQ(result.points_mm.size(), static_cast<size_t>(config.num_points()));
    ExpectPointsOnCentreline(result, tracker.plane(), line, 0.3);
    for (size_t k = 1; k < result.points_mm.size(); ++k) {
      // Spaced along the smoothed curve: the chord is the spacing to within its sag.
      EXPECT_NEAR((result.points_mm[k] - result.points_mm[k - 1]).norm(), config.point_spacing_mm(),
                  1e-3);
    }
  }
}

TEST(WireTracker, ArcOfKnownRadius) {
  const auto config = Config();
  // A quarter circle of radius 80 px from straight up at the insertion, bending right.
  const Vector2d centre(256.5 + 80, 400.5);
  std::vector<Vector2d> arc = {Vector2d(256.5, 490.5)};
  for (int k = 0; k <= 90; ++k) {
    const double t = k * kPi / 180;
    arc.push_back(centre + 80 * Vector2d(-std::cos(t), -std::sin(t)));
  }
  const cv::Mat frame = RenderAnalytic(512, 512, {{arc, kWireRadiusPx, 1.0}}, 0.8, 2.0, 2);
  WireTracker tracker(config);
  const TrackResult& result = tracker.Track(frame);
  ASSERT_TRUE(result.tip_valid) << result.reason;
  EXPECT_LT((result.tip_px - arc.back()).norm(), 0.5) << result.tip_px.transpose();
  ExpectPointsOnCentreline(result, tracker.plane(), arc, 0.3);
  // The whole tracked wire stays on the arc too, not only its first points.
  for (const auto& p : result.wire_px) EXPECT_LT(testing::DistanceToPolyline(p, arc), 0.5);
}

TEST(WireTracker, WireCrossingAVesselIsTrackedAcrossIt) {
  const auto config = Config();
  const std::vector<Vector2d> wire = {{256.5, 490.5}, {270.5, 150.5}};
  // A contrast-filled vessel 30 px wide across the wire, and one along it, beside it.
  const Tube across{{{100.5, 300.5}, {420.5, 280.5}}, 15, 0.35};
  const Tube beside{{{290.5, 500.5}, {300.5, 100.5}}, 12, 0.35};
  const cv::Mat frame =
      RenderAnalytic(512, 512, {{wire, kWireRadiusPx, 1.0}, across, beside}, 0.8, 2.0, 3);
  WireTracker tracker(config);
  const TrackResult& result = tracker.Track(frame);
  ASSERT_TRUE(result.tip_valid) << result.reason;
  EXPECT_LT((result.tip_px - wire.back()).norm(), 0.6) << result.tip_px.transpose();
  // Sub-pixel everywhere, the vessels' edges next to it included.
  for (const auto& p : result.wire_px) EXPECT_LT(testing::DistanceToPolyline(p, wire), 1.0);
}

TEST(WireTracker, NoWireNoTip) {
  const auto config = Config();
  const Tube vessel{{{256.5, 511.5}, {256.5, 0.5}}, 14, 0.35};
  const cv::Mat frame = RenderAnalytic(512, 512, {vessel}, 0.8, 2.0, 4);
  WireTracker tracker(config);
  const TrackResult& result = tracker.Track(frame);
  EXPECT_FALSE(result.tip_valid);
  EXPECT_TRUE(result.points_mm.empty());
  EXPECT_NE(result.reason.find("no wire"), std::string::npos) << result.reason;
}

TEST(WireTracker, TipOutsideTheViewIsNotValid) {
  const auto config = Config();
  const std::vector<Vector2d> wire = {{256.5, 490.5}, {256.5, -20.5}};  // through the top edge
  const cv::Mat frame = RenderAnalytic(512, 512, {{wire, kWireRadiusPx, 1.0}}, 0.8, 2.0, 5);
  WireTracker tracker(config);
  const TrackResult& result = tracker.Track(frame);
  EXPECT_FALSE(result.tip_valid);
  EXPECT_NE(result.reason.find("edge of the image"), std::string::npos) << result.reason;
}

TEST(WireTracker, FlatFramesHaveNoTip) {
  const auto config = Config();
  for (int value : {0, 128, 255}) {
    WireTracker tracker(config);
    const TrackResult& result = tracker.Track(cv::Mat(512, 512, CV_8UC1, cv::Scalar(value)));
    EXPECT_FALSE(result.tip_valid);
    EXPECT_NE(result.reason.find("flat frame"), std::string::npos) << result.reason;
  }
}

// Uniform noise is ridge everywhere, and a path through it always reaches the insertion point:
// without the seed-fraction rule most such frames gave a confident tip (15 of 20 at 1024 px).
TEST(WireTracker, NoiseHasNoWire) {
  const auto config = Config();
  cv::RNG rng(7);
  for (int k = 0; k < 12; ++k) {
    WireTracker tracker(config);
    cv::Mat noise(512, 512, k % 2 == 0 ? CV_16UC1 : CV_8UC1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, k % 2 == 0 ? 65536 : 256);
    const TrackResult& result = tracker.Track(noise);
    EXPECT_FALSE(result.tip_valid) << "noise frame " << k;
    EXPECT_NE(result.reason.find("no distinct wire"), std::string::npos) << result.reason;
  }
  // A wire over a noisy but realistic background still is one.
  WireTracker tracker(config);
  const Vector2d base(256.5, 490.5), tip(256.5, 300.5);
  const cv::Mat frame = RenderAnalytic(512, 512, {{{base, tip}, kWireRadiusPx, 1.0}}, 0.8, 2.0, 9);
  EXPECT_TRUE(tracker.Track(frame).tip_valid) << tracker.last().reason;
}

TEST(WireTracker, AJumpBeyondTheGateIsRejectedAndTheTrackRecovers) {
  auto config = Config();
  WireTracker tracker(config);
  const Vector2d base(256.5, 490.5);
  // Frames 1-3: the tip advances 1 mm per frame. Frame 4: the tip 20 mm farther than
  // expected (beyond the 10 mm gate): rejected. Then it stays there: after
  // reacquire_after_frames misses the track is dropped and the new tip taken.
  const double px_per_mm = 1.0 / MmPerPx(config);
  auto frame_with_tip_at = [&](double length_mm, uint64_t seed) {
    return RenderAnalytic(512, 512,
                          {{{base, base - Vector2d(0, length_mm * px_per_mm)}, kWireRadiusPx, 1.0}},
                          0.8, 2.0, seed);
  };
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(tracker.Track(frame_with_tip_at(30 + k, 10 + k)).tip_valid);
  const TrackResult& jumped = tracker.Track(frame_with_tip_at(53, 20));
  EXPECT_FALSE(jumped.tip_valid);
  EXPECT_NE(jumped.reason.find("beyond the gate"), std::string::npos) << jumped.reason;
  bool recovered = false;
  for (int k = 0; k < config.tip_filter().reacquire_after_frames() + 2 && !recovered; ++k)
    recovered = tracker.Track(frame_with_tip_at(53, 30 + k)).tip_valid;
  EXPECT_TRUE(recovered);
}

TEST(TipFilter, AMissForgetsTheVelocityBecauseALostTipStopsTheWire) {
  const auto config = Config();
  TipFilter filter(config.tip_filter());
  for (int k = 0; k < 6; ++k) {  // 2 mm per frame up
    filter.Predict();
    filter.Update(Vector2d(0, 2.0 * k));
  }
  const Vector2d moving = *filter.Predict();
  EXPECT_NEAR(moving.y(), 12, 0.5);  // the velocity carries the prediction on
  filter.Miss();
  for (int k = 0; k < 3; ++k) {
    const Vector2d held = *filter.Predict();
    EXPECT_NEAR(held.y(), moving.y(), 1e-9) << "miss " << k;
    filter.Miss();
  }
}

TEST(WireTracker, AfterAFrameWithoutATipTheWholeFrameIsSearchedAgain) {
  auto config = Config();
  WireTracker tracker(config);
  const Vector2d base(256.5, 490.5);
  const double px_per_mm = 1.0 / MmPerPx(config);
  // The wire from below the frame's insertion point (470.5) up to length_mm above it.
  auto frame_with_tip_at = [&](double length_mm, uint64_t seed) {
    return RenderAnalytic(
        512, 512, {{{base, Vector2d(256.5, 470.5 - length_mm * px_per_mm)}, kWireRadiusPx, 1.0}},
        0.8, 2.0, seed);
  };
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(tracker.Track(frame_with_tip_at(30 + k, 40 + k)).tip_valid);
  // A frame that shows only the first 2 mm (shorter than min_wire_length_mm): no tip, and its
  // short wire must not become the next frame's search window.
  EXPECT_FALSE(tracker.Track(frame_with_tip_at(2, 50)).tip_valid);
  const TrackResult& back = tracker.Track(frame_with_tip_at(32, 51));
  ASSERT_TRUE(back.tip_valid) << back.reason;
  EXPECT_NEAR(back.tip_mm.y(), 32, 0.3);
}

}  // namespace
}  // namespace gw::tracker
