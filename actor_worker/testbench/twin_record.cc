#include "actor_worker/testbench/twin_record.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

namespace gw::actor {

namespace {

// The header's columns, by name, so the readers survive columns added later.
std::map<std::string, size_t> Columns(const std::string& header) {
  std::map<std::string, size_t> columns;
  std::stringstream fields(header);
  std::string name;
  for (size_t k = 0; std::getline(fields, name, ','); ++k) columns[name] = k;
  return columns;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream fields(line);
  std::string field;
  while (std::getline(fields, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

class CsvRows {
 public:
  CsvRows(const std::filesystem::path& path, const std::vector<std::string>& needed)
      : path_(path), in_(path) {
    if (!in_) return;
    std::string header;
    std::getline(in_, header);
    columns_ = Columns(header);
    for (const std::string& n : needed)
      if (!columns_.count(n)) throw std::runtime_error(path.string() + ": no column '" + n + "'");
  }
  bool Next() {
    std::string line;
    while (in_ && std::getline(in_, line)) {
      ++line_;
      if (line.empty()) continue;
      fields_ = Split(line);
      // A last line cut short is the row the twin was writing when it was killed: not a row.
      if (fields_.size() < columns_.size() && in_.peek() == std::char_traits<char>::eof())
        return false;
      return true;
    }
    return false;
  }
  bool Has(const std::string& name) const { return columns_.count(name) > 0; }
  const std::string& Text(const std::string& name) const {
    const size_t k = columns_.at(name);
    if (k >= fields_.size()) Fail("too few fields");
    return fields_[k];
  }
  double Number(const std::string& name) const {
    try {
      return std::stod(Text(name));
    } catch (const std::exception&) {
      Fail("'" + name + "' is not a number");
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(path_.string() + ":" + std::to_string(line_ + 1) + ": " + what);
  }
  std::filesystem::path path_;
  std::ifstream in_;
  std::map<std::string, size_t> columns_;
  std::vector<std::string> fields_;
  int line_ = 0;
};

}  // namespace

std::map<uint64_t, TwinTruthRow> ReadTwinTruth(const std::filesystem::path& csv) {
  std::map<uint64_t, TwinTruthRow> truth;
  CsvRows rows(
      csv, {"frame_seq", "stamp_s", "tip_x_mm", "tip_y_mm", "tip_z_mm", "tip_branch", "entangled"});
  while (rows.Next()) {
    TwinTruthRow r;
    r.frame_seq = static_cast<uint64_t>(rows.Number("frame_seq"));
    r.stamp_s = rows.Number("stamp_s");
    r.tip_mm = {rows.Number("tip_x_mm"), rows.Number("tip_y_mm"), rows.Number("tip_z_mm")};
    r.tip_branch = rows.Text("tip_branch");
    r.entangled = rows.Number("entangled") != 0;
    if (rows.Has("published_s")) r.published_s = rows.Number("published_s");
    truth[r.frame_seq] = r;
  }
  return truth;
}

std::vector<TwinDeviceRow> ReadTwinDevice(const std::filesystem::path& csv) {
  std::vector<TwinDeviceRow> device;
  CsvRows rows(csv, {"received_s", "translation_mm_s", "rotation_rad_s"});
  while (rows.Next()) {
    device.push_back({rows.Number("received_s"), rows.Number("translation_mm_s"),
                      rows.Number("rotation_rad_s")});
  }
  return device;
}

std::optional<gw::learner::EpisodeOutcome> TrueOutcome(
    const std::map<uint64_t, TwinTruthRow>& truth, const gw::sim::VesselTree& vessel,
    const EvaluatedTrajectory& trajectory, uint64_t first_frame_seq, uint64_t last_frame_seq,
    double success_radius_mm) {
  using gw::learner::EpisodeOutcome;
  const auto last = truth.find(last_frame_seq);
  if (last == truth.end()) return std::nullopt;
  if ((last->second.tip_mm - trajectory.target_mm).norm() <= success_radius_mm)
    return EpisodeOutcome::kSuccess;
  for (auto it = truth.lower_bound(first_frame_seq);
       it != truth.end() && it->first <= last_frame_seq; ++it) {
    if (it->second.entangled) return EpisodeOutcome::kEntanglement;
  }
  const int tip_branch = vessel.BranchIndex(last->second.tip_branch);
  if (tip_branch >= 0 && !vessel.IsAncestorOrSelf(tip_branch, trajectory.target_branch))
    return EpisodeOutcome::kWrongBranch;
  return EpisodeOutcome::kTimeout;
}

LoopLatencies DeviceLatencies(const std::vector<BenchStepRecord>& steps,
                              const std::vector<TwinDeviceRow>& device,
                              const std::map<uint64_t, TwinTruthRow>& truth) {
  constexpr double kWindowS = 0.5;
  LoopLatencies latencies;
  auto same = [](double a, double b) {
    return std::abs(a - b) <= 1e-3 * std::max(1.0, std::abs(b));
  };
  // `value` lies from `before` towards `command`, both ends included.
  auto between = [&](double value, double before, double command) {
    return same(value, before) || same(value, command) ||
           (value >= std::min(before, command) && value <= std::max(before, command));
  };
  const BenchStepRecord* previous = nullptr;
  for (const BenchStepRecord& r : steps) {
    if (r.command_sent_s <= 0) continue;
    const bool repeated = previous != nullptr && previous->episode == r.episode &&
                          previous->translation_mm_s == r.translation_mm_s &&
                          previous->rotation_rad_s == r.rotation_rad_s;
    previous = &r;
    if (repeated) continue;
    auto it =
        std::lower_bound(device.begin(), device.end(), r.command_sent_s,
                         [](const TwinDeviceRow& row, double t) { return row.received_s < t; });
    const TwinDeviceRow before = it == device.begin() ? TwinDeviceRow{0, 0, 0} : *std::prev(it);
    if (same(before.translation_mm_s, r.translation_mm_s) &&
        same(before.rotation_rad_s, r.rotation_rad_s))
      continue;
    bool responded = false;
    for (; it != device.end() && it->received_s < r.command_sent_s + kWindowS; ++it) {
      if (!responded &&
          between(it->translation_mm_s, before.translation_mm_s, r.translation_mm_s) &&
          between(it->rotation_rad_s, before.rotation_rad_s, r.rotation_rad_s) &&
          !(same(it->translation_mm_s, before.translation_mm_s) &&
            same(it->rotation_rad_s, before.rotation_rad_s))) {
        responded = true;
        latencies.acquired_to_device_s.push_back(it->received_s - r.frame_stamp_s);
        if (const auto t = truth.find(r.frame_seq); t != truth.end() && t->second.published_s > 0)
          latencies.published_to_device_s.push_back(it->received_s - t->second.published_s);
      }
      if (same(it->translation_mm_s, r.translation_mm_s) &&
          same(it->rotation_rad_s, r.rotation_rad_s)) {
        latencies.acquired_to_setpoint_s.push_back(it->received_s - r.frame_stamp_s);
        break;
      }
    }
  }
  return latencies;
}

}  // namespace gw::actor
