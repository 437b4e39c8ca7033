// Centreline-tree files (JSON), so a segmented CT can replace the built-in model.
//
// Format (units mm; extra keys are refused so a typo is never ignored):
//   {
//     "name": "my_liver",
//     "units": "mm",
//     "branches": [
//       {"name": "ivc", "parent": null, "navigable": false,
//        "points": [[x, y, z, radius], ...]},
//       {"name": "rhv", "parent": "ivc", "navigable": true, "points": [...]}
//     ],
//     "insertion": {"branch": "ivc", "point": [x, y, z], "direction": [dx, dy, dz]}
//   }
// A parent is listed before its children; a child's first point lies inside its parent's
// lumen; "navigable" marks the larger branches targets may be drawn from (default true).
// Errors name the file and the place: "tree.json:14:22: branches[1].points[3]: radius must be
// > 0, got -1", "tree.json: branch 'rhv' names parent 'ivx', which does not exist".
#pragma once

#include <string>

#include "sim_core/anatomy/vessel_tree.h"

namespace gw::sim {

VesselSpec LoadVesselFile(const std::string& path);
VesselSpec ParseVesselJson(const std::string& text, const std::string& source);
// Writes a spec in the format above (e.g. the built-in model, as a template to edit).
std::string VesselToJson(const VesselSpec& spec);

// A built-in model (built_in_vessels.h: "porcine_liver_v1", "porcine_liver_v2",
// "aortic_route_v1") or a path to a JSON file; throws VesselError with the reason.
VesselSpec LoadVesselSpec(const std::string& name_or_path);
VesselTree LoadVessel(const std::string& name_or_path);

}  // namespace gw::sim
