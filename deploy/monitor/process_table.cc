#include "deploy/monitor/process_table.h"

#include <algorithm>
#include <cstdio>
#include <ostream>

#include "deploy/monitor/domain_graph.h"
#include "deploy/monitor/sample_fields.h"
#include "idl/dds/testbench_names.h"

namespace gw::monitor {

namespace rl = gw::rl::v2;
namespace tb = gw::tb::v2;

void ProcessTable::Beat(ProcessRow row, double now_s) {
  Heartbeat& beat = beats_[{row.role, row.id}];
  beat.row = std::move(row);
  beat.seen_s = now_s;
}

void ProcessTable::Observe(const rl::ActorStatus& status, double now_s) {
  ProcessRow row;
  row.role = "actor_worker";
  row.id = std::to_string(status.actor_id());
  row.state = ActorStateName(status.state());
  row.host = status.hostname();
  row.pid = status.pid();
  row.episodes = static_cast<int64_t>(status.episodes());
  row.env_steps_per_s = status.env_steps_per_s();
  row.versions_behind = static_cast<int64_t>(status.versions_behind());
  Beat(std::move(row), now_s);
}

void ProcessTable::Observe(const rl::TrainingStats& stats, double now_s) {
  ProcessRow row;
  row.role = "learner";
  row.state = "TRAINING";
  row.episodes = static_cast<int64_t>(stats.episodes());
  row.env_steps_per_s = stats.env_steps_per_s();
  Beat(std::move(row), now_s);
}

void ProcessTable::Observe(const tb::ManipulatorState& state, double now_s) {
  ProcessRow row;
  row.role = "manipulator";
  row.state = gw::dds::ManipulatorModeName(state.mode());
  if (state.estop_latched()) row.state += " (e-stop latched)";
  Beat(std::move(row), now_s);
}

void ProcessTable::Observe(const tb::TrackingPoints& points, double now_s) {
  ProcessRow row;
  row.role = "tracker";
  row.state = points.tip_valid() ? "TRACKING" : "LOST: " + points.reason();
  Beat(std::move(row), now_s);
}

void ProcessTable::Observe(const tb::ManipulatorCommand& command, double now_s) {
  if (command.source() != "policy") return;  // teleop and safety writers are not the testbench
  ProcessRow row;
  row.role = "testbench";
  row.state = command.mode() == tb::COMMAND_VELOCITY ? "DRIVING" : "COMMANDING";
  Beat(std::move(row), now_s);
}

void ProcessTable::Observe(const tb::FluoroFrame& /*frame*/, double now_s) {
  ProcessRow row;
  row.role = "twin";
  row.state = "IMAGING";
  Beat(std::move(row), now_s);
}

void ProcessTable::Observe(const rl::IngestGate& gate) {
  // The newest taken is the newest written: one writer's samples arrive in order (best effort
  // may lose one, never reorder), and a restarted learner's gate_seq starts again.
  gate_seen_ = true;
  gate_open_ = gate.open();
  gate_waiting_episodes_ = gate.waiting_episodes();
}

namespace {

bool Numeric(const std::string& text) {
  return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
}

bool Before(const ProcessRow& a, const ProcessRow& b) {
  if (a.role != b.role) return a.role < b.role;
  if (Numeric(a.id) && Numeric(b.id) && a.id.size() != b.id.size()) {
    return a.id.size() < b.id.size();
  }
  return a.id < b.id;
}

}  // namespace

std::vector<ProcessRow> ProcessTable::Rows(
    const std::vector<gw::dds::DiscoveredParticipant>& participants, double now_s) const {
  std::map<std::pair<std::string, std::string>, ProcessRow> rows;
  for (const auto& participant : participants) {
    const ProcessIdentity identity = IdentityOf(participant);
    ProcessRow row;
    row.role = identity.role;
    row.id = identity.id;
    row.host = identity.host;
    row.pid = identity.pid;
    row.state = "alive";
    rows[{row.role, row.id}] = row;
  }
  for (const auto& [key, beat] : beats_) {
    const auto it = rows.find(key);
    ProcessRow row = beat.row;
    row.heartbeat_age_s = now_s - beat.seen_s;
    if (row.role == "learner" && gate_seen_ && !gate_open_) {
      row.state = "INTAKE CLOSED (" + std::to_string(gate_waiting_episodes_) + " waiting)";
    }
    if (it == rows.end()) {
      row.state = "GONE (was " + row.state + ")";
    } else {
      // Discovery knows host and pid for every gwnav process; samples only for actors. Its host
      // wins: on a multi-host domain it carries the address (network namespaces, or machines
      // cloned from one image, share a hostname).
      if (!it->second.host.empty()) row.host = it->second.host;
      if (row.pid == 0) row.pid = it->second.pid;
    }
    rows[key] = row;
  }
  std::vector<ProcessRow> out;
  for (auto& [key, row] : rows) out.push_back(std::move(row));
  std::sort(out.begin(), out.end(), Before);
  return out;
}

void PrintProcessTable(const std::vector<ProcessRow>& rows, std::ostream& out) {
  const char* format = "%-13s %-4s %-26s %9s %9s %9s %6s  %s\n";
  char line[320];
  std::snprintf(line, sizeof line, format, "role", "id", "state", "heartbeat", "episodes",
                "steps/s", "behind", "host (pid)");
  out << line;
  auto text = [](const char* f, auto value, bool present) {
    char buffer[32] = "-";
    if (present) std::snprintf(buffer, sizeof buffer, f, value);
    return std::string(buffer);
  };
  for (const ProcessRow& row : rows) {
    const std::string host = (row.host.empty() ? "?" : row.host) + " (" +
                             (row.pid > 0 ? std::to_string(row.pid) : "?") + ")";
    std::snprintf(
        line, sizeof line, format, row.role.c_str(), row.id.empty() ? "-" : row.id.c_str(),
        row.state.substr(0, 26).c_str(),
        text("%.1f s", row.heartbeat_age_s, row.heartbeat_age_s >= 0).c_str(),
        text("%lld", static_cast<long long>(row.episodes), row.episodes >= 0).c_str(),
        text("%.1f", row.env_steps_per_s, row.env_steps_per_s >= 0).c_str(),
        text("%lld", static_cast<long long>(row.versions_behind), row.versions_behind >= 0).c_str(),
        host.c_str());
    out << line;
  }
}

}  // namespace gw::monitor
