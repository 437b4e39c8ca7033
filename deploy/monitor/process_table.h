// What `gw-monitor status` shows: one row per process on the domain, from discovery (who is
// there, host and pid) and from the samples each role writes (its state and heartbeat):
//
//   role           heartbeat                 state
//   actor_worker   ActorStatus (by actor_id) ActorState; episodes, env steps/s, versions behind
//   learner        TrainingStats             "training", its episodes and env steps/s
//   manipulator    ManipulatorState          its mode (IDLE, MOVING, ESTOP, ...)
//   tracker        TrackingPoints            "tracking", or "lost: <reason>"
//   testbench      ManipulatorCommand        the last command's mode (source "policy")
//   twin           FluoroFrame               "imaging"
//
// While the newest IngestGate sample says the learner's intake is closed, the learner's state is
// "INTAKE CLOSED (N waiting)" instead of "TRAINING". The gate is published on change only and a
// monitor's reader is best effort and volatile (it never holds a writer back), so a monitor
// knows the gate from its first change after the monitor started; before that it shows TRAINING.
// A process seen in samples but no longer in discovery stays in the table as GONE, its
// heartbeat age growing, so a crashed actor is visible rather than silently missing. A process
// in discovery without samples yet (a monitor, a process that has not written) shows "alive".
// Not thread-safe: one thread observes and reads.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "idl/dds/participant.h"

namespace gw::monitor {

struct ProcessRow {
  std::string role, id, state, host;
  int64_t pid = 0;
  double heartbeat_age_s = -1;  // < 0: none seen
  int64_t episodes = -1;        // < 0: not applicable
  double env_steps_per_s = -1;
  int64_t versions_behind = -1;
};

class ProcessTable {
 public:
  // Each at `now_s` on a monotone clock.
  void Observe(const gw::rl::v2::ActorStatus& status, double now_s);
  void Observe(const gw::rl::v2::TrainingStats& stats, double now_s);
  void Observe(const gw::tb::v2::ManipulatorState& state, double now_s);
  void Observe(const gw::tb::v2::TrackingPoints& points, double now_s);
  void Observe(const gw::tb::v2::ManipulatorCommand& command, double now_s);
  void Observe(const gw::tb::v2::FluoroFrame& frame, double now_s);
  // Not a heartbeat: only the learner row's state (above), from the newest sample taken.
  void Observe(const gw::rl::v2::IngestGate& gate);

  // Discovered processes and those seen in samples, sorted by role, then id (numerically where
  // both are numbers).
  std::vector<ProcessRow> Rows(const std::vector<gw::dds::DiscoveredParticipant>& participants,
                               double now_s) const;

 private:
  struct Heartbeat {
    ProcessRow row;  // state and figures as last observed
    double seen_s = 0;
  };
  void Beat(ProcessRow row, double now_s);
  std::map<std::pair<std::string, std::string>, Heartbeat> beats_;  // (role, id)
  bool gate_seen_ = false, gate_open_ = true;
  uint32_t gate_waiting_episodes_ = 0;
};

// A fixed-width table with a header line.
void PrintProcessTable(const std::vector<ProcessRow>& rows, std::ostream& out);

}  // namespace gw::monitor
