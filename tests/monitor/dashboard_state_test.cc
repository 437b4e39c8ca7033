// DashboardState: live TrainingStats extend the history, a finished round adds an evaluation
// point once, EvalResults make the live Table 1, the JSON says all of it, and the frame comes
// back as a PNG with the tracked wire drawn where the tracker's image plane puts it.
#include "deploy/monitor/dashboard/dashboard_state.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

namespace m = gw::monitor;
namespace rl = gw::rl::v2;
namespace tb = gw::tb::v2;

namespace {

m::RunHistory History() {
  m::RunHistory history;
  m::MetricsPoint point;
  point.wall_s = 10;
  point.env_steps = 500;
  history.metrics.push_back(point);
  history.evaluations.push_back({1, 400, 8, 0.5});
  return history;
}

rl::TrainingStats Stats(double wall_s, uint64_t round, float success) {
  rl::TrainingStats stats;
  stats.wall_time_s(wall_s);
  stats.env_steps(1000);
  stats.eval_round(round);
  stats.success_rate(success);
  stats.live_actors(15);
  return stats;
}

gw::config::TrackerConfig Tracker() {
  gw::config::TrackerConfig tracker;
  tracker.set_pixel_pitch_mm(0.5);
  tracker.set_magnification(1.0);
  tracker.set_insertion_u_px(20);
  tracker.set_insertion_v_px(60);
  return tracker;
}

}  // namespace

TEST(DashboardState, LiveStatsExtendTheHistoryAndAddEachRoundOnce) {
  m::DashboardState state(History(), "/runs/x", 42, Tracker());
  state.Observe(Stats(9, 1, 0.5f), 100);  // older than the history's last point: not added
  state.Observe(Stats(11, 2, 0.75f), 101);
  state.Observe(Stats(12, 2, 0.75f), 102);  // the same round again
  const std::string json = state.Json(103);
  EXPECT_NE(json.find(R"("wall_s":[10,11,12])"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("evaluations":[{"round":1,"env_steps":400,"wall_s":8,"success":0.5},)"
                      R"({"round":2,"env_steps":1000,"wall_s":11,"success":0.75}])"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find(R"("live_actors":15)"), std::string::npos);
  EXPECT_NE(json.find(R"("age_s":1)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("testbench":null)"), std::string::npos);
}

TEST(DashboardState, EvalResultsMakeTheNewestRoundsTable) {
  m::DashboardState state({}, "", 1, Tracker());
  auto result = [](uint64_t round, const char* branch, rl::EpisodeOutcome outcome) {
    rl::EvalResult r;
    r.eval_round(round);
    r.target_branch(branch);
    r.outcome(outcome);
    return r;
  };
  state.Observe(result(3, "left", rl::OUTCOME_SUCCESS));
  state.Observe(result(4, "left", rl::OUTCOME_WRONG_BRANCH));
  state.Observe(result(4, "right", rl::OUTCOME_SUCCESS));
  state.Observe(result(3, "right", rl::OUTCOME_SUCCESS));  // late, of the older round
  const std::string json = state.Json(0);
  EXPECT_NE(json.find(R"("table1":{"round":4,"episodes":2,)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"({"branch":"left","episodes":1,"success":0,"wrong_branch":1,)"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find(R"("source":"live")"), std::string::npos);
}

TEST(DashboardState, TheFrameIsAPngWithTheTrackedWireOnIt) {
  m::DashboardState state({}, "", 1, Tracker());
  EXPECT_FALSE(state.FramePng());
  tb::FluoroFrame frame;
  frame.frame_seq(7);
  frame.width(80);
  frame.height(80);
  frame.format(tb::PIXEL_MONO8);
  frame.pixels(std::vector<uint8_t>(80 * 80, 128));
  state.Observe(frame);
  tb::TrackingPoints points;
  points.tip_valid(true);
  // A wire from (0, 0) mm to (10, 0) mm: pixels (20, 60) to (40, 60) at 0.5 mm per pixel.
  points.points_image_mm({10, 0, 5, 0, 0, 0});
  state.Observe(points);
  const auto png = state.FramePng();
  ASSERT_TRUE(png);
  const cv::Mat image =
      cv::imdecode(std::vector<uchar>(png->begin(), png->end()), cv::IMREAD_COLOR);
  ASSERT_EQ(image.cols, 80);
  const auto at = [&](int u, int v) { return image.at<cv::Vec3b>(v, u); };
  EXPECT_EQ(at(5, 5), cv::Vec3b(128, 128, 128));  // the frame itself, gray
  EXPECT_GT(at(30, 60)[2], 200) << "the wire (orange) between the tip and the insertion point";
  EXPECT_LT(at(30, 60)[0], 60);
  EXPECT_NE(at(40, 66), cv::Vec3b(128, 128, 128)) << "the tip's circle (radius 6) around (40, 60)";
  // A malformed frame (too few pixels) is not drawn, not read past its end.
  frame.frame_seq(8);
  frame.pixels(std::vector<uint8_t>(10, 0));
  state.Observe(frame);
  EXPECT_FALSE(state.FramePng());
}

TEST(DashboardState, AReloadedHistoryTakesOverWhatLiveStatsAddedAndKeepsWhatIsNewer) {
  m::DashboardState state(History(), "/runs/x", 42, Tracker());
  state.Observe(Stats(11, 2, 0.75f), 101);
  state.Observe(Stats(12, 2, 0.75f), 102);
  // The files now hold the point at 11 s, with its training success, and round 2.
  m::RunHistory newer = History();
  m::MetricsPoint point;
  point.wall_s = 11;
  point.train_success = 0.4;
  newer.metrics.push_back(point);
  newer.evaluations.push_back({2, 1000, 11, 0.75});
  state.Reload(newer);
  const std::string json = state.Json(103);
  EXPECT_NE(json.find(R"("wall_s":[10,11,12])"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("train_success":[null,0.4,null])"), std::string::npos) << json;
  EXPECT_EQ(json.find(R"("round":2,)"), json.rfind(R"("round":2,)")) << "round 2 twice: " << json;
}
