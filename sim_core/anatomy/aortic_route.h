// The built-in vessel model "aortic_route_v1": an adult human arterial route from the right
// groin to the aortic arch, at anatomical scale, for the long-insertion case (a wire 400-900 mm
// inside, against the liver's 40-200 mm): simulator cost per step against the number of wire
// nodes, and insertion lengths up to 1,500 mm. Not a navigation task of the paper.
//
// Anatomy (adult textbook values, rounded): the right common femoral and external iliac artery
// (radius 4 mm, the insertion), the common iliac (5 mm) to the aortic bifurcation; the abdominal
// aorta (9 mm) with the renal arteries (3 mm), the superior mesenteric and the coeliac trunk
// (3.5 mm) leaving it; the descending thoracic aorta (11 mm) left of the spine; the arch (14 mm)
// turning anteriorly and to the right into the ascending aorta down to the aortic root; off the
// arch the brachiocephalic trunk (6 mm), the left common carotid (4 mm) and the left subclavian
// (5 mm); the left common iliac (5 mm) is the wrong way at the bifurcation (not navigable).
// From the insertion to the aortic root the centreline is about 1,050 mm long.
// Frame as the liver's: x lateral (patient's left > 0), y anterior-posterior (> 0 anterior),
// z cranial, origin at the aortic bifurcation. Units mm. Deterministic.
#pragma once

#include "sim_core/anatomy/vessel_tree.h"

namespace gw::sim {

VesselSpec AorticRouteV1();

}  // namespace gw::sim
