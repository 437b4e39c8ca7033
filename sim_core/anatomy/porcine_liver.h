// The built-in vessel models "porcine_liver_v1" and "porcine_liver_v2": a procedural porcine
// liver venous tree, and a seeded generator of its variations (for generalisation work).
//
// Anatomy (docs/architecture.md, section 7, after Karstensen et al., IJCARS 2022, porcine liver
// veins): inferior vena cava (IVC) about 16 mm in diameter in the pig, splitting into vena hepatica
// dextra, intermedia and sinistra with ostia of 10-16 mm that taper to 4-5 mm over 60-100 mm;
// each with 3-6 larger side branches of 2-6 mm diameter leaving 40-70 deg off the parent; two
// small inferior veins below the trifurcation as entanglement traps (not navigable). The
// insertion point is on the IVC axis 40 mm below the trifurcation, pointing cranially (+z).
// Frame: x lateral (patient's left > 0), y anterior-posterior (depth, away from the detector),
// z cranial. Units mm. Deterministic: the same parameters (or seed) give the same tree.
//
// v1 joins each vein to its parent as a plain union of tubes, so every ostium has a sharp lip on
// which an angled tip can catch and fold (gw-sim sweep: with the tip aimed at vena hepatica
// intermedia it jams 14 mm in at 2 N). Real confluences are funnel-shaped; v2 flares each ostium
// (the `*_flare_*` fields below): the branch keeps its centreline, and its radius is widened by
// the full flare while the centreline is still inside the parent's lumen, then by a
// quadratically vanishing amount over the flare length beyond the parent's wall, so the
// widening meets the nominal taper without a kink (the same push runs 44 mm in). Targets lie on
// the centrelines, so v1 and v2 share their target sets.
#pragma once

#include <cstdint>
#include <string>

#include "sim_core/anatomy/vessel_tree.h"

namespace gw::sim {

struct HepaticVeinParameters {
  const char* name;
  double azimuth_deg;       // around the IVC axis, 0 = +x
  double elevation_deg;     // angle off the IVC axis (+z) at the ostium
  double curvature_per_mm;  // how fast the vein bends further away from the IVC axis
  double ostium_radius_mm;
  double end_radius_mm;
  double length_mm;
  int side_branches;
};

struct LiverParameters {
  double ivc_radius_mm = 8.0;
  double ivc_above_trifurcation_mm = 35.0;  // length of the IVC beyond the hepatic ostia
  double trifurcation_z_mm = 0.0;
  HepaticVeinParameters veins[3] = {
      {"vena_hepatica_dextra", 180.0, 55.0, 0.004, 7.0, 2.25, 95.0, 5},
      {"vena_hepatica_intermedia", 80.0, 30.0, 0.005, 5.5, 2.25, 70.0, 4},
      {"vena_hepatica_sinistra", 10.0, 50.0, 0.004, 6.0, 2.25, 80.0, 4},
  };
  double side_branch_angle_min_deg = 40.0;
  double side_branch_angle_max_deg = 70.0;
  double side_radius_min_mm = 1.0;  // 2 mm diameter
  double side_radius_max_mm = 3.0;  // 6 mm diameter
  double side_length_min_mm = 25.0;
  double side_length_max_mm = 45.0;
  // Ostium flares (0 = v1's sharp union of tubes).
  double vein_flare_mm = 0.0;         // hepatic veins leaving the IVC
  double vein_flare_length_mm = 0.0;  // beyond the IVC wall
  double side_flare_mm = 0.0;         // side branches leaving a hepatic vein
  double side_flare_length_mm = 0.0;  // beyond the vein's wall
  bool inferior_traps = true;
  uint64_t layout_seed = 1;  // where side branches sit on their parent
};

// The spec of a liver tree; VesselTree validates it.
VesselSpec MakeLiverSpec(const LiverParameters& parameters);

// porcine_liver_v1: the nominal parameters above.
VesselSpec PorcineLiverV1();
// porcine_liver_v2: v1 with flared ostia (LiverV2Parameters).
LiverParameters LiverV2Parameters();
VesselSpec PorcineLiverV2();

// A variation: every angle +-10 deg, radii and lengths +-15 %, 3-6 side branches per vein,
// layout from the seed. Seed 0 is not special; the same seed always gives the same tree.
LiverParameters SampleLiverParameters(uint64_t seed);

}  // namespace gw::sim
