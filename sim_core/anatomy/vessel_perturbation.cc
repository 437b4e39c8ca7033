#include "sim_core/anatomy/vessel_perturbation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace gw::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Attachment {
  size_t parent_point = 0;        // nearest centreline point of the parent (original geometry)
  Vec3 offset_mm = Vec3::Zero();  // from that point to the attached point
};

Attachment Attach(const BranchSpec& parent, const Vec3& p) {
  Attachment a;
  double best = 1e300;
  for (size_t k = 0; k < parent.points_mm.size(); ++k) {
    const double d = (parent.points_mm[k] - p).squaredNorm();
    if (d < best) {
      best = d;
      a.parent_point = k;
    }
  }
  a.offset_mm = p - parent.points_mm[a.parent_point];
  return a;
}

// Where an attached point lies on the perturbed parent.
Vec3 Follow(const Attachment& a, const BranchSpec& original, const BranchSpec& perturbed) {
  const size_t k = a.parent_point;
  const double radius_ratio = perturbed.radii_mm[k] / original.radii_mm[k];
  return perturbed.points_mm[k] + radius_ratio * a.offset_mm;
}

}  // namespace

VesselSpec PerturbVessel(const VesselSpec& spec, const VesselPerturbation& p) {
  if (p.radius_scale_sd < 0 || p.angle_sd_deg < 0 || p.length_scale_sd < 0)
    throw VesselError("PerturbVessel: standard deviations must be >= 0");
  std::mt19937_64 rng(p.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 2 * kPi);
  auto scale = [&](double sd) { return std::clamp(1.0 + sd * normal(rng), 0.5, 1.5); };

  VesselSpec out = spec;
  std::vector<Eigen::Matrix3d> turns(spec.branches.size(), Eigen::Matrix3d::Identity());
  std::map<std::string, size_t> index;
  for (size_t b = 0; b < spec.branches.size(); ++b) index[spec.branches[b].name] = b;
  for (size_t b = 0; b < spec.branches.size(); ++b) {
    const BranchSpec& original = spec.branches[b];
    BranchSpec& branch = out.branches[b];
    if (original.points_mm.size() < 2)
      throw VesselError("PerturbVessel: branch '" + original.name + "' has < 2 points");
    // The draws come in a fixed order per branch, so a seed names one phantom.
    const double radius_scale = scale(p.radius_scale_sd);
    const double length_scale = scale(p.length_scale_sd);
    const double angle_rad = p.angle_sd_deg * kPi / 180.0 * normal(rng);
    const double azimuth_rad = uniform(rng);
    for (double& r : branch.radii_mm) r *= radius_scale;
    if (original.parent.empty()) continue;  // the root stays where the introducer holds it
    const auto parent = index.find(original.parent);
    if (parent == index.end() || parent->second >= b)
      throw VesselError("PerturbVessel: branch '" + original.name + "' has no parent before it");
    const Attachment a = Attach(spec.branches[parent->second], original.points_mm.front());
    const Vec3 start = Follow(a, spec.branches[parent->second], out.branches[parent->second]);
    const Vec3 direction = (original.points_mm[1] - original.points_mm[0]).normalized();
    // An axis perpendicular to the first direction, at the drawn azimuth.
    const Vec3 helper = std::abs(direction.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = direction.cross(helper).normalized(), e2 = direction.cross(e1);
    const Vec3 axis = std::cos(azimuth_rad) * e1 + std::sin(azimuth_rad) * e2;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
    turns[b] = turn;
    for (size_t k = 0; k < original.points_mm.size(); ++k) {
      branch.points_mm[k] =
          start + turn * (length_scale * (original.points_mm[k] - original.points_mm.front()));
    }
  }
  // The insertion point follows its branch.
  if (const auto it = index.find(spec.insertion.branch); it != index.end()) {
    const Attachment a = Attach(spec.branches[it->second], spec.insertion.point_mm);
    out.insertion.point_mm = Follow(a, spec.branches[it->second], out.branches[it->second]);
    out.insertion.direction = turns[it->second] * spec.insertion.direction;
  }
  out.name = spec.name + "+perturbed(seed " + std::to_string(p.seed) + ")";
  VesselTree check(out);  // every invariant, or VesselError naming the branch
  return out;
}

}  // namespace gw::sim
