// Shared set-ups for the simulator tests: simple vessels with known geometry and wire configs
// whose parameters make a closed form apply.
#pragma once

#include <cmath>
#include <string>

#include "idl/config/sim.pb.h"
#include "sim_core/anatomy/vessel_tree.h"
#include "sim_core/physics/wire_model.h"

namespace gw::sim::testing {

// A straight branch of constant radius: points every 2 mm from `start` along `direction`.
inline BranchSpec StraightBranch(const std::string& name, const std::string& parent,
                                 const Vec3& start, const Vec3& direction, double length_mm,
                                 double radius_mm) {
  BranchSpec b;
  b.name = name;
  b.parent = parent;
  for (double s = 0; s <= length_mm + 1e-9; s += 2.0) {
    b.points_mm.push_back(start + s * direction);
    b.radii_mm.push_back(radius_mm);
  }
  return b;
}

// A straight tube along +z from z = -50 to z = length - 50, radius r; insertion at z = -40.
inline VesselSpec StraightTube(double radius_mm, double length_mm = 300) {
  VesselSpec spec;
  spec.name = "straight_tube";
  BranchSpec b;
  b.name = "tube";
  for (double z = -50; z <= length_mm - 50 + 1e-9; z += 2.0) {
    b.points_mm.emplace_back(0, 0, z);
    b.radii_mm.push_back(radius_mm);
  }
  spec.branches.push_back(b);
  spec.insertion = {"tube", Vec3(0, 0, -40), Vec3::UnitZ()};
  return spec;
}

// A Y: a trunk along +z, two children leaving at +-angle in the x-z plane (left: -x).
inline VesselSpec YBifurcation(double angle_deg = 40, double trunk_radius = 4,
                               double child_radius = 2.5) {
  VesselSpec spec;
  spec.name = "y_bifurcation";
  spec.branches.push_back(
      StraightBranch("trunk", "", Vec3(0, 0, -60), Vec3::UnitZ(), 60, trunk_radius));
  const double a = angle_deg * 3.14159265358979323846 / 180.0;
  for (int side = 0; side < 2; ++side) {
    const Vec3 dir((side == 0 ? -1 : 1) * std::sin(a), 0, std::cos(a));
    spec.branches.push_back(StraightBranch(side == 0 ? "left" : "right", "trunk",
                                           Vec3(0, 0, -2), dir, 80, child_radius));
  }
  spec.insertion = {"trunk", Vec3(0, 0, -55), Vec3::UnitZ()};
  return spec;
}

// A straight trunk along z with one side branch leaving at z = 0, angle_deg off the trunk's
// axis, towards azimuth_deg around it (0 = +x, 90 = +y), starting 0.4 trunk radii off the axis
// as the liver's side branches do (porcine_liver.cc); 40 mm long. Insertion 75 mm below the
// ostium.
inline VesselSpec SideBranch(double angle_deg, double trunk_radius, double side_radius,
                             double azimuth_deg = 0) {
  VesselSpec spec;
  spec.name = "side_branch";
  spec.branches.push_back(
      StraightBranch("trunk", "", Vec3(0, 0, -80), Vec3::UnitZ(), 160, trunk_radius));
  constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
  const double a = angle_deg * kRadPerDeg, az = azimuth_deg * kRadPerDeg;
  const Vec3 radial(std::cos(az), std::sin(az), 0);
  spec.branches.push_back(StraightBranch("side", "trunk", 0.4 * trunk_radius * radial,
                                         std::sin(a) * radial + std::cos(a) * Vec3::UnitZ(), 40,
                                         side_radius));
  spec.insertion = {"trunk", Vec3(0, 0, -75), Vec3::UnitZ()};
  return spec;
}

// A tube of radius r: 40 mm straight along +z, then a circular bend of angle `bend_rad` and
// centreline radius bend_radius_mm within the x-z plane, then 80 mm straight on.
inline VesselSpec BentTube(double bend_rad, double bend_radius_mm = 20, double radius_mm = 2) {
  VesselSpec spec;
  spec.name = "bent_tube";
  BranchSpec b;
  b.name = "tube";
  auto add = [&](const Vec3& p) {
    b.points_mm.push_back(p);
    b.radii_mm.push_back(radius_mm);
  };
  for (double z = -40; z < 0; z += 2.0) add(Vec3(0, 0, z));
  const Vec3 center(bend_radius_mm, 0, 0);
  const int arc_points = std::max(2, static_cast<int>(bend_rad * bend_radius_mm));
  for (int k = 0; k <= arc_points; ++k) {
    const double phi = bend_rad * k / arc_points;
    add(center + bend_radius_mm * Vec3(-std::cos(phi), 0, std::sin(phi)));
  }
  const Vec3 end = b.points_mm.back();
  const Vec3 exit(std::sin(bend_rad), 0, std::cos(bend_rad));
  for (double s = 2; s <= 80; s += 2.0) add(end + s * exit);
  spec.branches.push_back(b);
  spec.insertion = {"tube", Vec3(0, 0, -35), Vec3::UnitZ()};
  return spec;
}

// The default wire config (actor_worker.pbtxt's sim block) without the need of a file.
inline gw::config::SimConfig DefaultSimConfig() {
  gw::config::SimConfig c;
  *c.mutable_wire() = WirePreset("radifocus_m");
  c.mutable_stepper()->set_substeps_per_control_step(3);
  c.mutable_stepper()->set_max_newton_iterations(8);
  c.mutable_stepper()->set_newton_tolerance(1e-3);
  c.mutable_stepper()->set_rayleigh_mass_damping(0.1);
  c.mutable_stepper()->set_rayleigh_stiffness_damping(0.2);
  c.mutable_stepper()->set_linear_solver(gw::config::StepperConfig::LAPACK_BAND);
  c.mutable_contact()->set_stiffness_n_per_mm(50);
  c.mutable_contact()->set_friction_coefficient(0.1);
  c.mutable_contact()->set_friction_smoothing_speed_mm_s(0.5);
  c.set_max_inserted_length_mm(400);
  c.set_initial_inserted_length_mm(25);  // holds the 20 mm angled tip
  auto* imaging = c.mutable_imaging();
  imaging->set_source_to_image_mm(1200);
  imaging->set_source_to_isocenter_mm(800);
  imaging->set_pixel_pitch_mm(0.3);
  imaging->set_width_px(1024);
  imaging->set_height_px(1024);
  return c;
}

}  // namespace gw::sim::testing
