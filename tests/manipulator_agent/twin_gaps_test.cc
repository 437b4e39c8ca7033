// The twin's sim-to-real gaps, each on its own: the presets load (ideal is no gap at all), the
// real C-arm stands off the registered one by the registration gap, slip and dead band act on
// the wire, stiffness and friction scale the simulator's.
#include "manipulator_agent/twin/twin_gaps.h"

#include <gtest/gtest.h>

#include "deploy/runtime/process_config.h"
#include "idl/config/config_loader.h"
#include "sim_core/anatomy/vessel_file.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::manipulator {
namespace {

gw::config::TwinConfig Load(const std::string& role) {
  gw::config::TwinConfig c;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath(role), &c,
                             [&](gw::config::ConfigChecker& k) { CheckTwinConfig(c, k); });
  return c;
}

TEST(TwinGaps, TheIdealPresetChangesNothingAndTheBenchPresetEverything) {
  const auto ideal = Load("twin"), bench = Load("twin_bench");
  EXPECT_EQ(ideal.preset(), "ideal");
  EXPECT_EQ(bench.preset(), "bench");
  const gw::sim::VesselSpec model = gw::sim::LoadVesselSpec("porcine_liver_v2");
  const gw::sim::VesselSpec phantom = PhantomSpec(model, ideal.gaps());
  EXPECT_EQ(phantom.branches[3].points_mm, model.branches[3].points_mm);
  const gw::config::SimConfig sim = gw::sim::testing::DefaultSimConfig();
  const gw::config::SimConfig ideal_sim = PhantomSimConfig(sim, ideal.gaps());
  EXPECT_EQ(ideal_sim.contact().friction_coefficient(), sim.contact().friction_coefficient());
  gw::sim::CArmGeometry g;
  const gw::sim::CArmGeometry real = RealCArm(g, ideal.gaps());
  EXPECT_EQ(real.isocenter_mm, g.isocenter_mm);
  EXPECT_EQ(real.source_to_isocenter_mm, g.source_to_isocenter_mm);
  // The bench preset: every gap is on.
  const auto& b = bench.gaps();
  EXPECT_GT(b.geometry().radius_scale_sd(), 0);
  EXPECT_NE(b.stiffness_scale(), 1);
  EXPECT_NE(b.friction_scale(), 1);
  EXPECT_NE(b.registration().offset_x_mm(), 0);
  EXPECT_LT(b.photons_scale(), 1);
  EXPECT_GT(b.device().backlash_mm(), 0);
  EXPECT_GT(b.device().translation_slip(), 0);
  EXPECT_GT(b.frame_jitter_s(), 0);
  EXPECT_NEAR(PhantomSimConfig(sim, b).wire().shaft_bending_stiffness_n_mm2(),
              sim.wire().shaft_bending_stiffness_n_mm2() * b.stiffness_scale(), 1e-9);
}

TEST(TwinGaps, ThePhantomsSimulatorFollowsTheCarriageWithoutADriveRampOfItsOwn) {
  // A model trained with the bench's drive ramp: the twin's carriage already ramps, so its
  // simulator must not ramp the carriage's motion a second time.
  gw::config::SimConfig sim = gw::sim::testing::DefaultSimConfig();
  sim.mutable_drive()->set_max_translation_acceleration_mm_s2(50);
  sim.mutable_drive()->set_max_rotation_acceleration_rad_s2(30);
  const gw::config::SimConfig phantom = PhantomSimConfig(sim, Load("twin").gaps());
  EXPECT_EQ(phantom.drive().max_translation_acceleration_mm_s2(), 0);
  EXPECT_EQ(phantom.drive().max_rotation_acceleration_rad_s2(), 0);
}

TEST(TwinGaps, TheRealCArmStandsOffTheRegistrationByTheGap) {
  gw::sim::CArmGeometry g;
  g.isocenter_mm = {10, 20, 30};
  gw::config::TwinGapsConfig gaps;
  gaps.mutable_registration()->set_offset_x_mm(2);
  gaps.mutable_registration()->set_offset_z_mm(-1.5);
  const gw::sim::CArm registered(g), real(RealCArm(g, gaps));
  // A point at the isocentre images 2 mm right and 1.5 mm down of where the model says.
  const Eigen::Vector3d p = g.isocenter_mm;
  const Eigen::Vector2d shift = real.ToIsocenterMm(p) - registered.ToIsocenterMm(p);
  EXPECT_NEAR(shift.x(), 2, 1e-9);
  EXPECT_NEAR(shift.y(), -1.5, 1e-9);
  // A magnification error of 2 % scales the image of the tree about its isocentre by 1.02.
  gw::config::TwinGapsConfig m;
  m.mutable_registration()->set_magnification_error(0.02);
  const gw::sim::CArm bigger(RealCArm(g, m));
  EXPECT_NEAR(bigger.magnification() / registered.magnification(), 1.02, 1e-12);
}

TEST(TwinGaps, SlipLosesItsShareOfTheTranslationAndTheDeadBandSwallowsSlowCommands) {
  const gw::sim::VesselTree vessel(gw::sim::testing::YBifurcation(40));
  const gw::config::SimConfig sim = gw::sim::testing::DefaultSimConfig();
  auto pushed_mm = [&](double slip, double dead_band_mm_s, double speed_mm_s) {
    gw::config::TwinGapsConfig gaps;
    gaps.mutable_device()->set_translation_slip(slip);
    gaps.mutable_device()->set_dead_band_mm_s(dead_band_mm_s);
    TwinSettings s;
    s.carriage.start_inserted_mm = 0;
    ApplyDeviceGaps(gaps, &s);
    TwinMotionModel twin(s, sim, vessel, 1.0 / 7.5, {6.28, 10});
    const double before = twin.wire()->inserted_mm, carriage_before = twin.State().wire_inserted_mm;
    twin.SetTarget(speed_mm_s, 0);
    for (int k = 0; k < 2000; ++k) twin.Step(0.001);
    twin.SetTarget(0, 0);
    for (int k = 0; k < 1000; ++k) twin.Step(0.001);
    const double carriage = twin.State().wire_inserted_mm - carriage_before;
    return std::make_pair(twin.wire()->inserted_mm - before, carriage);
  };
  const auto [no_slip_mm, carriage_mm] = pushed_mm(0, 0, 5);
  EXPECT_GT(carriage_mm, 8);
  EXPECT_NEAR(no_slip_mm, carriage_mm, 0.05);
  const auto [slipped_mm, carriage2_mm] = pushed_mm(0.1, 0, 5);
  EXPECT_NEAR(slipped_mm, 0.9 * carriage2_mm, 0.05);
  const auto [dead_mm, dead_carriage_mm] = pushed_mm(0, 0.2, 0.15);
  EXPECT_EQ(dead_carriage_mm, 0);
  EXPECT_NEAR(dead_mm, 0, 1e-9);
}

}  // namespace
}  // namespace gw::manipulator
