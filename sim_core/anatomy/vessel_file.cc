#include "sim_core/anatomy/vessel_file.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "sim_core/anatomy/built_in_vessels.h"
#include "sim_core/anatomy/json.h"

namespace gw::sim {
namespace {

using Kind = JsonValue::Kind;

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const JsonValue& at, const std::string& path,
                         const std::string& what) const {
    throw VesselError(source_ + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                      ": " + path + ": " + what);
  }

  const JsonValue& Require(const JsonValue& object, const std::string& key, const std::string& path,
                           Kind kind) const {
    const JsonValue* v = object.Find(key);
    if (!v) Fail(object, path, "missing \"" + key + "\"");
    if (v->kind != kind) {
      Fail(*v, path + "." + key,
           std::string("must be ") + JsonValue::KindName(kind) + ", got " +
               JsonValue::KindName(v->kind));
    }
    return *v;
  }

  void OnlyKeys(const JsonValue& object, const std::string& path,
                const std::set<std::string>& allowed) const {
    for (const auto& [key, value] : object.object) {
      if (!allowed.count(key)) Fail(value, path, "unknown key \"" + key + "\"");
    }
  }

  Vec3 ReadVec3(const JsonValue& v, const std::string& path) const {
    if (v.kind != Kind::kArray || v.array.size() != 3) Fail(v, path, "must be [x, y, z]");
    Vec3 out;
    for (int i = 0; i < 3; ++i) {
      if (v.array[i].kind != Kind::kNumber || !std::isfinite(v.array[i].number)) {
        Fail(v.array[i], path, "coordinates must be finite numbers");
      }
      out[i] = v.array[i].number;
    }
    return out;
  }

 private:
  const std::string& source_;
};

}  // namespace

VesselSpec ParseVesselJson(const std::string& text, const std::string& source) {
  JsonValue root;
  try {
    root = ParseJson(text, source);
  } catch (const JsonError& e) {
    throw VesselError(e.what());
  }
  Reader r(source);
  if (root.kind != Kind::kObject) r.Fail(root, "file", "must be a JSON object");
  r.OnlyKeys(root, "file", {"name", "units", "branches", "insertion"});
  VesselSpec spec;
  spec.name = r.Require(root, "name", "file", Kind::kString).string;
  if (const JsonValue* units = root.Find("units")) {
    if (units->kind != Kind::kString || units->string != "mm") {
      r.Fail(*units, "units", "only \"mm\" is supported");
    }
  }
  const JsonValue& branches = r.Require(root, "branches", "file", Kind::kArray);
  for (size_t i = 0; i < branches.array.size(); ++i) {
    const JsonValue& b = branches.array[i];
    const std::string path = "branches[" + std::to_string(i) + "]";
    if (b.kind != Kind::kObject) r.Fail(b, path, "must be an object");
    r.OnlyKeys(b, path, {"name", "parent", "navigable", "points"});
    BranchSpec branch;
    branch.name = r.Require(b, "name", path, Kind::kString).string;
    if (const JsonValue* parent = b.Find("parent")) {
      if (parent->kind == Kind::kString) {
        branch.parent = parent->string;
      } else if (parent->kind != Kind::kNull) {
        r.Fail(*parent, path + ".parent", "must be a branch name or null");
      }
    }
    if (const JsonValue* nav = b.Find("navigable")) {
      if (nav->kind != Kind::kBool) r.Fail(*nav, path + ".navigable", "must be true or false");
      branch.navigable = nav->boolean;
    }
    const JsonValue& points = r.Require(b, "points", path, Kind::kArray);
    for (size_t k = 0; k < points.array.size(); ++k) {
      const JsonValue& p = points.array[k];
      const std::string ppath = path + ".points[" + std::to_string(k) + "]";
      if (p.kind != Kind::kArray || p.array.size() != 4) {
        r.Fail(p, ppath, "must be [x, y, z, radius]");
      }
      double v[4];
      for (int c = 0; c < 4; ++c) {
        if (p.array[c].kind != Kind::kNumber) r.Fail(p.array[c], ppath, "must hold numbers");
        v[c] = p.array[c].number;
        if (!std::isfinite(v[c])) r.Fail(p.array[c], ppath, "must hold finite numbers, not NaN");
      }
      if (v[3] <= 0) {
        std::ostringstream got;
        got << v[3];
        r.Fail(p.array[3], ppath, "radius must be > 0, got " + got.str());
      }
      branch.points_mm.emplace_back(v[0], v[1], v[2]);
      branch.radii_mm.push_back(v[3]);
    }
    spec.branches.push_back(std::move(branch));
  }
  const JsonValue& insertion = r.Require(root, "insertion", "file", Kind::kObject);
  r.OnlyKeys(insertion, "insertion", {"branch", "point", "direction"});
  spec.insertion.branch = r.Require(insertion, "branch", "insertion", Kind::kString).string;
  spec.insertion.point_mm =
      r.ReadVec3(r.Require(insertion, "point", "insertion", Kind::kArray), "insertion.point");
  spec.insertion.direction = r.ReadVec3(
      r.Require(insertion, "direction", "insertion", Kind::kArray), "insertion.direction");
  return spec;
}

VesselSpec LoadVesselFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw VesselError(path + ": cannot open vessel file");
  std::ostringstream text;
  text << file.rdbuf();
  return ParseVesselJson(text.str(), path);
}

std::string VesselToJson(const VesselSpec& spec) {
  std::ostringstream out;
  out << std::setprecision(6);
  out << "{\n  \"name\": \"" << spec.name << "\",\n  \"units\": \"mm\",\n  \"branches\": [\n";
  for (size_t i = 0; i < spec.branches.size(); ++i) {
    const BranchSpec& b = spec.branches[i];
    out << "    {\"name\": \"" << b.name
        << "\", \"parent\": " << (b.parent.empty() ? "null" : "\"" + b.parent + "\"")
        << ", \"navigable\": " << (b.navigable ? "true" : "false") << ",\n     \"points\": [";
    for (size_t k = 0; k < b.points_mm.size(); ++k) {
      const Vec3& p = b.points_mm[k];
      out << (k ? ", " : "") << "[" << p.x() << ", " << p.y() << ", " << p.z() << ", "
          << b.radii_mm[k] << "]";
    }
    out << "]}" << (i + 1 < spec.branches.size() ? "," : "") << "\n";
  }
  const auto& ins = spec.insertion;
  out << "  ],\n  \"insertion\": {\"branch\": \"" << ins.branch << "\", \"point\": ["
      << ins.point_mm.x() << ", " << ins.point_mm.y() << ", " << ins.point_mm.z()
      << "], \"direction\": [" << ins.direction.x() << ", " << ins.direction.y() << ", "
      << ins.direction.z() << "]}\n}\n";
  return out.str();
}

VesselSpec LoadVesselSpec(const std::string& name_or_path) {
  if (std::optional<VesselSpec> built_in = BuiltInVessel(name_or_path)) return *built_in;
  return LoadVesselFile(name_or_path);
}

VesselTree LoadVessel(const std::string& name_or_path) {
  VesselSpec spec = LoadVesselSpec(name_or_path);
  try {
    return VesselTree(std::move(spec));
  } catch (const VesselError& e) {
    throw VesselError(name_or_path + ": " + e.what());  // tree rules: name the file too
  }
}

}  // namespace gw::sim
