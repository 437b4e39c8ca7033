// Targets for the testbench from a file: one per line, "branch,x_mm,y_mm,z_mm" (a header line
// of that text first), in the vessel model's frame (the registered model the tracker
// back-projects onto). The episodes run in the file's order.
//
// Every line is checked: the branch exists, is navigable and lies in one of the main branches
// the report has rows for, the point lies inside that branch's lumen, the numbers are finite.
// A bad line is an error naming the file, the line and what is wrong; nothing runs.
#pragma once

#include <filesystem>
#include <vector>

#include "actor_worker/task/evaluation_report.h"

namespace gw::actor {

std::vector<EvaluationTarget> ReadTargetsCsv(const std::filesystem::path& path,
                                             const gw::sim::VesselTree& vessel);

// The same format, written (for a run directory's record of what was asked).
void WriteTargetsCsv(const std::vector<EvaluationTarget>& targets,
                     const gw::sim::VesselTree& vessel, const std::filesystem::path& path);

}  // namespace gw::actor
