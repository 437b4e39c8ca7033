// The tracker on the simulator's synthetic fluoroscopy, with the simulator's projected tracking
// points as truth: a short push and a wiggle on the Y phantom at the default photon count.
// (tracker_bench measures the same over every condition; this asserts the default one.)
#include <gtest/gtest.h>

#include "deploy/runtime/process_config.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "tests/sim_core/sim_fixtures.h"
#include "tracker/core/wire_tracker.h"
#include "tracker/synthetic/simulated_sequence.h"
#include "tracker/synthetic/tracking_accuracy.h"

namespace gw::tracker {
namespace {

TEST(SimulatedTracking, TipWithinHalfAMillimetreOnTheYPhantom) {
  gw::config::ActorWorkerConfig actor;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("actor_worker"), &actor);
  gw::config::TrackerConfig base;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("tracker"), &base);
  const gw::sim::VesselTree vessel(gw::sim::testing::YBifurcation(40));
  const gw::sim::CArm carm(gw::sim::CArmFromConfig(actor.sim().imaging(), vessel));
  const gw::sim::ActionLimits limits{actor.task().max_rotation_speed_rad_s(),
                                     actor.task().max_translation_speed_mm_s()};
  TrackingAccuracy accuracy;
  for (Manoeuvre manoeuvre : {Manoeuvre::kStraightPush, Manoeuvre::kWiggle}) {
    const SimulatedEpisode episode = SimulateEpisode(
        actor.sim(), vessel, 1.0 / actor.task().control_frequency_hz(), limits, manoeuvre, 40, 3);
    const gw::sim::FluoroscopyRenderer renderer(vessel, carm, gw::sim::FluoroscopyOptions{});
    WireTracker tracker(TrackerConfigFor(carm, vessel, 2 * episode.wire_radius_mm, base));
    for (size_t k = 0; k < episode.shapes_mm.size(); ++k) {
      const TrackResult& result = tracker.Track(RenderStep(episode, renderer, k));
      accuracy.Add(true, episode.truth_mm[k], result.tip_valid, result.points_mm);
    }
  }
  const AccuracySummary s = accuracy.Summary();
  EXPECT_EQ(s.frames, 80);
  EXPECT_GE(s.valid_fraction, 0.95);
  EXPECT_LE(s.tip_error_mean_mm, 0.5);
  EXPECT_LE(s.point_error_mean_mm, 0.3);
  EXPECT_EQ(s.false_tip_fraction, 0.0);
}

TEST(TrackingAccuracy, MeasuresAgainstTheTruthCurve) {
  TrackingAccuracy accuracy;
  const std::vector<Eigen::Vector2d> truth = {{0, 10}, {0, 0}};
  accuracy.Add(true, truth, true, {{0.3, 10.4}, {0.2, 5}});  // tip 0.5 mm off, points 0.5, 0.2
  accuracy.Add(true, truth, true, {{0, 3}});                 // a false tip: 7 mm off
  accuracy.Add(true, truth, false, {});                      // visible, not tracked
  accuracy.Add(false, truth, false, {});                     // not visible, not tracked
  const AccuracySummary s = accuracy.Summary();
  EXPECT_EQ(s.visible_frames, 3);
  EXPECT_NEAR(s.valid_fraction, 2.0 / 3, 1e-12);
  EXPECT_NEAR(s.false_tip_fraction, 0.5, 1e-12);
  EXPECT_NEAR(s.tip_error_mean_mm, 0.5 * (0.5 + 7), 1e-9);
  EXPECT_NEAR(s.point_error_mean_mm, (0.5 + 0.2 + 0) / 3, 1e-9);
}

}  // namespace
}  // namespace gw::tracker
