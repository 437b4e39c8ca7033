// WireModel: the guidewire as the simulator sees it, built once from a WireConfig and const
// afterwards: material nodes at fixed arc lengths from the tip (about 1 mm edges on the tip,
// coarser on the shaft), stiffness per vertex (tapered over the tip), rest curvature of the
// angled tip, lumped masses. Node 0 is the tip; arc length s grows towards the base.
//
// Units: mm, N, s. Masses are in N s^2 / mm (= 1000 kg), so M a is in N with a in mm/s^2.
// Bending follows the discrete elastic rod (Bergou et al. 2008): the curvature binormal at
// vertex i, kb_i = 2 e_{i-1} x e_i / (|e_{i-1}||e_i| + e_{i-1}.e_i), has magnitude
// 2 tan(phi_i / 2) for a turning angle phi_i. The angled tip is a rest turning angle per vertex;
// the rest material curvature follows from the rest shape (rod_state.h), so its sign
// convention cannot drift from the energy's.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "idl/config/sim.pb.h"

namespace gw::sim {

struct WireModel {
  std::string name;
  // Per node (size N).
  std::vector<double> s_mm;  // arc length from the tip
  std::vector<double> mass;  // lumped, N s^2 / mm
  // Per edge j (node j to j+1, size N-1).
  std::vector<double> rest_length_mm;
  std::vector<double> axial_stiffness_n;  // EA
  std::vector<double> twist_inertia;      // rotational inertia of the edge, N mm s^2
  // Per vertex i (between edges i-1 and i; index i for i in 1..N-2; entries 0, N-1 unused).
  std::vector<double> voronoi_length_mm;          // (l_{i-1} + l_i) / 2
  std::vector<double> bending_stiffness_n_mm2;    // EI at the vertex
  std::vector<double> torsional_stiffness_n_mm2;  // GJ at the vertex
  std::vector<double> rest_turning_rad;           // turning angle of the rest shape (angled tip)
  // Rest material curvature at vertex i in the frames of edge i-1 (x, y) and edge i (z, w),
  // computed from RestShape() with the rest material frames (m2 = +y, m1 = m2 x t).
  std::vector<Eigen::Vector4d> rest_material_curvature;
  double contact_radius_mm = 0.3;
  double outer_radius_mm = 0.445;

  int num_nodes() const { return static_cast<int>(s_mm.size()); }
  // Rest shape of the free wire, node 0 (tip) at the origin, the shaft along +z towards the
  // base, the angled tip bent within the x-z plane (towards -x seen from the base).
  std::vector<Eigen::Vector3d> RestShape() const;
};

// Builds the model for the first `length_mm` of the wire from the tip (the part that can be
// inserted, plus a margin); the rest of a 1.5 m wire is never simulated.
WireModel BuildWireModel(const gw::config::WireConfig& wire, double length_mm);

// Built-in parameter sets by name: "radifocus_m" (Terumo Radifocus M, angled, stiff, 0.035")
// and "steve_parity" (the stEVE benchmark's wire: E 80 / 17 GPa, radii 0.445 / 0.35 mm).
// Throws std::invalid_argument for another name.
gw::config::WireConfig WirePreset(const std::string& name);

}  // namespace gw::sim
