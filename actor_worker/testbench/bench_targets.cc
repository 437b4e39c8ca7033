#include "actor_worker/testbench/bench_targets.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gw::actor {

namespace {

constexpr const char* kHeader = "branch,x_mm,y_mm,z_mm";

// Whether p lies inside one of the branch's own tubes.
bool InsideBranch(const gw::sim::VesselTree& vessel, int branch, const Eigen::Vector3d& p) {
  const int first = vessel.first_segment(branch);
  const int count = static_cast<int>(vessel.branches()[branch].points_mm.size()) - 1;
  for (int s = first; s < first + count; ++s) {
    if (vessel.QuerySegment(s, p).margin_mm > 0) return true;
  }
  return false;
}

}  // namespace

std::vector<EvaluationTarget> ReadTargetsCsv(const std::filesystem::path& path,
                                             const gw::sim::VesselTree& vessel) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  const std::vector<int> mains = MainBranches(vessel);
  std::vector<EvaluationTarget> targets;
  std::string line;
  int line_number = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path.string() + ":" + std::to_string(line_number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (line_number == 1) {
      if (line != kHeader) fail("expected the header '" + std::string(kHeader) + "'");
      continue;
    }
    std::stringstream fields(line);
    std::string name, x, y, z, extra;
    if (!std::getline(fields, name, ',') || !std::getline(fields, x, ',') ||
        !std::getline(fields, y, ',') || !std::getline(fields, z, ',') ||
        std::getline(fields, extra, ','))
      fail("expected 4 fields (" + std::string(kHeader) + "), got '" + line + "'");
    EvaluationTarget t;
    t.target_branch = vessel.BranchIndex(name);
    if (t.target_branch < 0) fail("no branch '" + name + "' in vessel " + vessel.name());
    if (!vessel.branches()[t.target_branch].navigable)
      fail("branch '" + name + "' is not navigable");
    try {
      size_t used = 0;
      const std::string* texts[3] = {&x, &y, &z};
      for (int k = 0; k < 3; ++k) {
        t.point_mm[k] = std::stod(*texts[k], &used);
        if (used != texts[k]->size() || !std::isfinite(t.point_mm[k]))
          throw std::invalid_argument("");
      }
    } catch (const std::exception&) {
      fail("coordinates must be finite numbers, got '" + x + "," + y + "," + z + "'");
    }
    for (size_t m = 0; m < mains.size(); ++m) {
      if (vessel.IsAncestorOrSelf(mains[m], t.target_branch)) t.main_branch = static_cast<int>(m);
    }
    if (t.main_branch < 0) fail("branch '" + name + "' lies in no main branch of the report");
    if (!InsideBranch(vessel, t.target_branch, t.point_mm))
      fail("the point lies outside the lumen of branch '" + name + "'");
    targets.push_back(t);
  }
  if (targets.empty()) throw std::runtime_error(path.string() + ": no targets");
  return targets;
}

void WriteTargetsCsv(const std::vector<EvaluationTarget>& targets,
                     const gw::sim::VesselTree& vessel, const std::filesystem::path& path) {
  std::ofstream out(path);
  out.precision(17);
  out << kHeader << "\n";
  for (const EvaluationTarget& t : targets) {
    out << vessel.branches()[t.target_branch].name << "," << t.point_mm.x() << "," << t.point_mm.y()
        << "," << t.point_mm.z() << "\n";
  }
  if (!out.flush()) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace gw::actor
