// The field-of-view check against its closed form (a straight tube in the AP view, at the
// isocentre's depth, so every distance on the detector is the magnification times the world's),
// what the wire can reach, and the defaults: the built-in liver inside the default detector.
#include "sim_core/imaging/field_of_view.h"

#include <gtest/gtest.h>

#include "deploy/runtime/process_config.h"
#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "sim_core/anatomy/vessel_file.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

// StraightTube(2, 100): z from -50 to 50, radius 2, the wire entering at z = -40 along +z.
TEST(FieldOfView, TheWireReachesEverythingButTheVeinBehindItsInsertion) {
  const VesselTree tube(testing::StraightTube(2, 100));
  const std::vector<Vec3>& points = tube.branches()[0].points_mm;
  for (size_t k = 0; k < points.size(); ++k) {
    // Within one radius behind the insertion still counts: the tube around the entry point.
    EXPECT_EQ(tube.WireCanReach(0, k), points[k].z() >= -42 - 1e-9) << points[k].z();
  }
  Vec3 lo, hi;
  tube.ReachableBounds(&lo, &hi);
  EXPECT_NEAR(lo.z(), -44, 1e-9);  // the point at -42, minus its radius
  EXPECT_NEAR(hi.z(), 52, 1e-9);
  EXPECT_NEAR(lo.x(), -2, 1e-9);
  // The C-arm looks at the middle of it.
  gw::config::ImagingConfig imaging = testing::DefaultSimConfig().imaging();
  EXPECT_NEAR(CArmFromConfig(imaging, tube).isocenter_mm.z(), 4, 1e-9);
}

TEST(FieldOfView, ClearanceIsTheDistanceFromTheTubeToTheFramesEdge) {
  const VesselTree tube(testing::StraightTube(2, 100));
  gw::config::ImagingConfig imaging = testing::DefaultSimConfig().imaging();
  imaging.set_width_px(512);
  imaging.set_height_px(512);
  const CArm carm(CArmFromConfig(imaging, tube));
  // 512 px at 0.3 mm, magnification 1.5: 102.4 mm at the isocentre, 51.2 mm each side of it.
  // The tube's ends reach 46 + 2 mm from the isocentre (z = 4): 3.2 mm are left.
  const FieldOfViewReport within = CheckFieldOfView(carm, tube, 3.0);
  EXPECT_NEAR(within.field_of_view_mm[0], 102.4, 1e-9);
  EXPECT_NEAR(within.clearance_mm, 3.2, 1e-9);
  EXPECT_TRUE(within.ok());
  const FieldOfViewReport short_of = CheckFieldOfView(carm, tube, 5.0);
  ASSERT_FALSE(short_of.ok());
  ASSERT_EQ(short_of.outside.size(), 1u);
  EXPECT_EQ(short_of.outside[0].branch, "tube");
  EXPECT_NEAR(short_of.outside[0].beyond_edge_mm, 1.8, 1e-9);
  const std::vector<std::string> problems = short_of.Problems("sim.imaging");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("sim.imaging: the navigable branch 'tube' leaves the 102 x 102 mm"),
            std::string::npos)
      << problems[0];
}

TEST(FieldOfView, TheDefaultDetectorSeesTheWholeLiverAndTheOldOneDidNot) {
  gw::config::ActorWorkerConfig actor;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("actor_worker"), &actor);
  const VesselTree liver = LoadVessel(actor.task().vessel());
  const FieldOfViewReport view = CheckFieldOfView(
      CArm(CArmFromConfig(actor.sim().imaging(), liver)), liver, kTaskViewMarginMm);
  EXPECT_TRUE(view.ok()) << view.Problems("sim.imaging").front();
  EXPECT_GT(view.clearance_mm, kTaskViewMarginMm);
  gw::config::ImagingConfig old = actor.sim().imaging();
  old.set_width_px(512);
  old.set_height_px(512);
  const FieldOfViewReport old_view =
      CheckFieldOfView(CArm(CArmFromConfig(old, liver)), liver, kTaskViewMarginMm);
  ASSERT_FALSE(old_view.ok());
  bool dextra = false;
  for (const auto& o : old_view.outside)
    dextra |= o.branch == "vena_hepatica_dextra" && o.navigable;
  EXPECT_TRUE(dextra);
}

}  // namespace
}  // namespace gw::sim
