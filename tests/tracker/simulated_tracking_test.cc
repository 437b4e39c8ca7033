// The tracker on the simulator's synthetic fluoroscopy, with the simulator's projected tracking
// points as truth: a short push and a wiggle on the Y phantom at the default photon count.
// (tracker_bench measures the same over every condition; this asserts the default one.)
#include <gtest/gtest.h>

#include "deploy/runtime/process_config.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "tests/sim_core/sim_fixtures.h"
#include "tracker/core/wire_tracker.h"
#include "tracker/registration/vessel_registration.h"
#include "tracker/synthetic/simulated_sequence.h"
#include "tracker/synthetic/tracking_accuracy.h"

namespace gw::tracker {
namespace {

// The default configs, the Y phantom and the default C-arm over it.
struct YPhantom {
  gw::config::ActorWorkerConfig actor;
  gw::config::TrackerConfig base;
  gw::sim::VesselTree vessel{gw::sim::testing::YBifurcation(40)};
  gw::sim::CArm carm;
  gw::sim::ActionLimits limits;

  YPhantom() : carm(gw::sim::CArmGeometry{}) {
    gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("actor_worker"), &actor);
    gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("tracker"), &base);
    carm = gw::sim::CArm(gw::sim::CArmFromConfig(actor.sim().imaging(), vessel));
    limits = {actor.task().max_rotation_speed_rad_s(), actor.task().max_translation_speed_mm_s()};
  }
};

TEST(SimulatedTracking, TipWithinHalfAMillimetreOnTheYPhantom) {
  const YPhantom y;
  const auto& [actor, base, vessel, carm, limits] = y;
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

// Back-projected onto the phantom: a push up the trunk and into a child is placed in 3-D to
// well under a millimetre in the right branch; a wiggle rides along the 4 mm trunk's wall, at a
// depth one view cannot see, so its 3-D error is bounded by the lumen, not by the tracker.
TEST(SimulatedTracking, BackProjectionOnTheYPhantom) {
  const YPhantom y;
  const auto& [actor, base, vessel, carm, limits] = y;
  for (Manoeuvre manoeuvre : {Manoeuvre::kStraightPush, Manoeuvre::kWiggle}) {
    const SimulatedEpisode episode = SimulateEpisode(
        actor.sim(), vessel, 1.0 / actor.task().control_frequency_hz(), limits, manoeuvre, 60, 1);
    const gw::sim::FluoroscopyRenderer renderer(vessel, carm, gw::sim::FluoroscopyOptions{});
    const gw::config::TrackerConfig config =
        TrackerConfigFor(carm, vessel, 2 * episode.wire_radius_mm, base);
    WireTracker tracker(config);
    VesselRegistration registration(vessel, carm, config.back_projection(),
                                    config.tip_filter().reacquire_after_frames());
    BackProjectionAccuracy accuracy;
    for (size_t k = 0; k < episode.shapes_mm.size(); ++k) {
      const TrackResult& result = tracker.Track(RenderStep(episode, renderer, k));
      if (!result.tip_valid) continue;
      std::vector<Eigen::Vector2d> points_px;
      for (const auto& p : result.points_mm) points_px.push_back(tracker.plane().ToPixel(p));
      const BackProjection& fit = registration.Fit(result.wire_px, points_px);
      ASSERT_EQ(fit.points_world_mm.size(), fit.valid ? points_px.size() : 0u);
      accuracy.Add(
          fit.valid, fit.valid ? fit.points_world_mm[0] : Eigen::Vector3d::Zero(),
          episode.tip_world_mm[k],
          BranchHoldsTip(vessel, fit.tip_branch, episode.tip_branch[k], episode.tip_world_mm[k]));
    }
    const BackProjectionSummary s = accuracy.Summary();
    SCOPED_TRACE(ManoeuvreName(manoeuvre));
    EXPECT_GE(s.attempts, 55);
    EXPECT_GE(s.fitted_fraction, 0.95);
    if (manoeuvre == Manoeuvre::kStraightPush) {
      EXPECT_LE(s.tip_error_mean_mm, 0.5);
      EXPECT_GE(s.branch_agreement, 0.9);
    } else {
      EXPECT_LE(s.tip_error_mean_mm, 4.0);  // the trunk's radius
      EXPECT_GE(s.branch_agreement, 0.9);
    }
  }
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
