#include "sim_core/physics/wire_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim_core/physics/rod_geometry.h"

namespace gw::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

WireModel BuildWireModel(const gw::config::WireConfig& w, double length_mm) {
  WireModel m;
  m.name = w.name();
  m.contact_radius_mm = w.contact_radius_mm();
  m.outer_radius_mm = 0.5 * w.outer_diameter_mm();
  length_mm = std::min(length_mm, w.total_length_mm());

  // Nodes: tip edges up to the end of the tip, then shaft edges; a gradual change of edge
  // length (at most x1.5 per edge) keeps the discretisation smooth at the transition.
  double s = 0;
  double edge = w.tip_edge_length_mm();
  m.s_mm.push_back(0);
  while (s < length_mm - 1e-9) {
    const double target =
        s < w.tip_length_mm() - 1e-9 ? w.tip_edge_length_mm() : w.shaft_edge_length_mm();
    edge = std::min(target, 1.5 * edge);
    if (s < w.tip_length_mm() && s + edge > w.tip_length_mm() + 1e-9) {
      edge = w.tip_length_mm() - s;  // land a node on the tip/shaft transition
    }
    s += edge;
    m.s_mm.push_back(s);
  }
  const int n = m.num_nodes();

  const double density_per_mm = w.linear_density_kg_m() * 1e-3 * 1e-3;  // kg/mm -> N s^2/mm^2
  m.mass.assign(n, 0.0);
  for (int j = 0; j + 1 < n; ++j) {
    const double l = m.s_mm[j + 1] - m.s_mm[j];
    m.rest_length_mm.push_back(l);
    m.axial_stiffness_n.push_back(w.axial_stiffness_n());
    m.mass[j] += 0.5 * density_per_mm * l;
    m.mass[j + 1] += 0.5 * density_per_mm * l;
    // Solid cylinder about its axis: I = m r^2 / 2.
    m.twist_inertia.push_back(0.5 * density_per_mm * l * m.outer_radius_mm * m.outer_radius_mm);
  }

  // Stiffness tapers smoothly (cubic ease) from the tip value at s = 0 to the shaft value at
  // the end of the flexible tip.
  auto ei_at = [&](double s_mm) {
    const double u = std::clamp(s_mm / w.tip_length_mm(), 0.0, 1.0);
    const double ease = u * u * (3 - 2 * u);
    return w.tip_bending_stiffness_n_mm2() +
           ease * (w.shaft_bending_stiffness_n_mm2() - w.tip_bending_stiffness_n_mm2());
  };
  m.voronoi_length_mm.assign(n, 0.0);
  m.bending_stiffness_n_mm2.assign(n, 0.0);
  m.torsional_stiffness_n_mm2.assign(n, 0.0);
  m.rest_turning_rad.assign(n, 0.0);
  // The angled tip: the bend spans [bend_start, bend_start + tip_bend_length] with a constant
  // turning rate; a 1 mm straight end beyond it, as on angled hydrophilic wires.
  const double bend_start = std::min(1.0, 0.2 * w.tip_length_mm());
  const double bend_end = bend_start + w.tip_bend_length_mm();
  const double total_angle = w.tip_angle_deg() * kPi / 180.0;
  for (int i = 1; i + 1 < n; ++i) {
    const double l = 0.5 * (m.rest_length_mm[i - 1] + m.rest_length_mm[i]);
    m.voronoi_length_mm[i] = l;
    m.bending_stiffness_n_mm2[i] = ei_at(m.s_mm[i]);
    m.torsional_stiffness_n_mm2[i] = w.torsion_to_bending_ratio() * ei_at(m.s_mm[i]);
    // Turning angle owed to this vertex: the bend's angle over its Voronoi interval.
    const double lo = std::max(m.s_mm[i] - 0.5 * m.rest_length_mm[i - 1], bend_start);
    const double hi = std::min(m.s_mm[i] + 0.5 * m.rest_length_mm[i], bend_end);
    m.rest_turning_rad[i] = hi > lo ? total_angle * (hi - lo) / w.tip_bend_length_mm() : 0.0;
  }
  // Material curvature of the rest shape: (kb . m2, -kb . m1) in each adjacent edge's frame.
  const std::vector<Eigen::Vector3d> rest = m.RestShape();
  m.rest_material_curvature.assign(n, Eigen::Vector4d::Zero());
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 a = rest[i] - rest[i - 1], b = rest[i + 1] - rest[i];
    Vec3 kb;
    CurvatureBinormal(a, b, &kb, nullptr, nullptr);
    Eigen::Vector4d k;
    for (int side = 0; side < 2; ++side) {
      const Vec3 t = (side == 0 ? a : b).normalized();
      const Vec3 m2 = Vec3::UnitY();
      const Vec3 m1 = m2.cross(t);
      k[2 * side] = kb.dot(m2);
      k[2 * side + 1] = -kb.dot(m1);
    }
    m.rest_material_curvature[i] = k;
  }
  return m;
}

std::vector<Eigen::Vector3d> WireModel::RestShape() const {
  // Integrate from the base (last node) towards the tip: along -z (towards the tip) and
  // turning at each vertex by the rest angle, within the x-z plane.
  const int n = num_nodes();
  std::vector<Eigen::Vector3d> x(n);
  x[n - 1] = Eigen::Vector3d(0, 0, s_mm[n - 1]);
  double heading = 0;  // angle of the edge direction (towards the tip) from -z, towards +x
  for (int j = n - 2; j >= 0; --j) {
    if (j + 1 <= n - 2) heading += rest_turning_rad[j + 1];
    const Eigen::Vector3d dir(std::sin(heading), 0, -std::cos(heading));
    x[j] = x[j + 1] + rest_length_mm[j] * dir;
  }
  const Eigen::Vector3d tip = x[0];
  for (auto& p : x) p -= tip;
  return x;
}

gw::config::WireConfig WirePreset(const std::string& name) {
  gw::config::WireConfig w;
  if (name == "radifocus_m") {
    w.set_name("radifocus_m");
    w.set_total_length_mm(1500);
    w.set_outer_diameter_mm(0.89);
    w.set_tip_length_mm(30);
    w.set_tip_angle_deg(45);
    w.set_tip_bend_length_mm(20);
    w.set_shaft_bending_stiffness_n_mm2(150);
    w.set_tip_bending_stiffness_n_mm2(3);
    w.set_torsion_to_bending_ratio(0.75);
    w.set_axial_stiffness_n(10000);
    w.set_linear_density_kg_m(0.0048);
    w.set_tip_edge_length_mm(1);
    w.set_shaft_edge_length_mm(4);
    w.set_contact_radius_mm(0.3);
    return w;
  }
  if (name == "steve_parity") {
    // stEVE's default wire: shaft E = 80 GPa on r = 0.445 mm, tip E = 17 GPa on r = 0.35 mm.
    // EI = E pi r^4 / 4 (E in N/mm^2 = MPa): shaft 80e3 * pi * 0.445^4 / 4, tip 17e3 * ...
    const double ei_shaft = 80e3 * kPi * std::pow(0.445, 4) / 4.0;
    const double ei_tip = 17e3 * kPi * std::pow(0.35, 4) / 4.0;
    w.set_name("steve_parity");
    w.set_total_length_mm(1500);
    w.set_outer_diameter_mm(0.89);
    w.set_tip_length_mm(30);
    w.set_tip_angle_deg(45);
    w.set_tip_bend_length_mm(5);
    w.set_shaft_bending_stiffness_n_mm2(ei_shaft);
    w.set_tip_bending_stiffness_n_mm2(ei_tip);
    w.set_torsion_to_bending_ratio(1.0 / 1.3);  // G = E / (2 (1 + nu)), nu = 0.3: GJ = EI / 1.3
    w.set_axial_stiffness_n(80e3 * kPi * 0.445 * 0.445);
    w.set_linear_density_kg_m(6.45e3 * kPi * 0.445e-3 * 0.445e-3);  // nitinol 6450 kg/m^3
    w.set_tip_edge_length_mm(1);
    w.set_shaft_edge_length_mm(4);
    w.set_contact_radius_mm(0.445);
    return w;
  }
  throw std::invalid_argument("unknown wire '" + name + "' (built in: radifocus_m, steve_parity)");
}

}  // namespace gw::sim
