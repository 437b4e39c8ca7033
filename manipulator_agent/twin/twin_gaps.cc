#include "manipulator_agent/twin/twin_gaps.h"

#include <cmath>

#include "sim_core/anatomy/vessel_perturbation.h"

namespace gw::manipulator {

void CheckTwinConfig(const gw::config::TwinConfig& config, gw::config::ConfigChecker& checker) {
  (void)config;
  (void)checker;
}

gw::sim::VesselSpec PhantomSpec(const gw::sim::VesselSpec& model,
                                const gw::config::TwinGapsConfig& gaps) {
  const auto& g = gaps.geometry();
  if (g.radius_scale_sd() == 0 && g.angle_sd_deg() == 0 && g.length_scale_sd() == 0) return model;
  gw::sim::VesselPerturbation p;
  p.radius_scale_sd = g.radius_scale_sd();
  p.angle_sd_deg = g.angle_sd_deg();
  p.length_scale_sd = g.length_scale_sd();
  p.seed = g.seed();
  return gw::sim::PerturbVessel(model, p);
}

gw::config::SimConfig PhantomSimConfig(const gw::config::SimConfig& model,
                                       const gw::config::TwinGapsConfig& gaps) {
  gw::config::SimConfig sim = model;
  auto* wire = sim.mutable_wire();
  wire->set_shaft_bending_stiffness_n_mm2(wire->shaft_bending_stiffness_n_mm2() *
                                          gaps.stiffness_scale());
  wire->set_tip_bending_stiffness_n_mm2(wire->tip_bending_stiffness_n_mm2() *
                                        gaps.stiffness_scale());
  sim.mutable_contact()->set_friction_coefficient(sim.contact().friction_coefficient() *
                                                  gaps.friction_scale());
  // The twin's device is the drive: its carriage ramps, and the simulator follows the carriage.
  // A drive ramp of the training simulator on top would ramp the motion twice.
  sim.clear_drive();
  return sim;
}

gw::sim::CArmGeometry RealCArm(const gw::sim::CArmGeometry& registered,
                               const gw::config::TwinGapsConfig& gaps) {
  gw::sim::CArmGeometry real = registered;
  const auto& r = gaps.registration();
  // The phantom lies offset from where the model is registered: the same as the isocentre
  // offset the other way, along the image's horizontal axis (rotated by the view) and z.
  const double lao_rad = registered.lao_deg * 3.14159265358979323846 / 180.0;
  const Eigen::Vector3d u_axis(std::cos(lao_rad), std::sin(lao_rad), 0);
  real.isocenter_mm -= r.offset_x_mm() * u_axis + r.offset_z_mm() * Eigen::Vector3d::UnitZ();
  real.lao_deg += r.lao_error_deg();
  // Magnification = source_to_image / source_to_isocenter: the table (phantom) higher or lower.
  real.source_to_isocenter_mm = registered.source_to_isocenter_mm / (1.0 + r.magnification_error());
  return real;
}

void ApplyDeviceGaps(const gw::config::TwinGapsConfig& gaps, TwinSettings* settings) {
  settings->carriage.backlash_mm = gaps.device().backlash_mm();
  settings->dead_band_mm_s = gaps.device().dead_band_mm_s();
  settings->dead_band_rad_s = gaps.device().dead_band_rad_s();
  settings->translation_slip = gaps.device().translation_slip();
}

}  // namespace gw::manipulator
