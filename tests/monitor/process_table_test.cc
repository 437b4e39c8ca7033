// The process table: rows from discovery and heartbeats, gone processes kept and marked,
// heartbeat ages, numeric order of ids.
#include "deploy/monitor/process_table.h"

#include <gtest/gtest.h>

#include <sstream>

namespace m = gw::monitor;
namespace rl = gw::rl::v2;
namespace tb = gw::tb::v2;

namespace {

gw::dds::DiscoveredParticipant Peer(const std::string& name, int64_t pid) {
  gw::dds::DiscoveredParticipant p;
  p.name = name;
  p.guid_prefix = name;
  p.host = "hostB";
  p.pid = pid;
  return p;
}

rl::ActorStatus Status(uint32_t id, rl::ActorState state, uint64_t behind) {
  rl::ActorStatus s;
  s.actor_id(id);
  s.state(state);
  s.versions_behind(behind);
  s.episodes(40 + id);
  s.env_steps_per_s(500.0f);
  s.hostname("hostB");
  s.pid(1000 + id);
  return s;
}

}  // namespace

TEST(ProcessTable, RowsJoinDiscoveryAndHeartbeats) {
  m::ProcessTable table;
  table.Observe(Status(10, rl::ACTOR_TRAINING, 2), 100.0);
  table.Observe(Status(2, rl::ACTOR_EVALUATING, 0), 101.0);
  rl::TrainingStats stats;
  stats.episodes(99);
  stats.env_steps_per_s(1234.0f);
  table.Observe(stats, 101.5);
  const auto rows = table.Rows({Peer("learner", 7), Peer("actor_worker:2", 1002),
                                Peer("actor_worker:10", 1010), Peer("monitor:55", 55)},
                               102.0);
  ASSERT_EQ(rows.size(), 4u);
  // actor_worker 2 before 10 (numeric), then learner, then monitor.
  EXPECT_EQ(rows[0].id, "2");
  EXPECT_EQ(rows[0].state, "EVALUATING");
  EXPECT_DOUBLE_EQ(rows[0].heartbeat_age_s, 1.0);
  EXPECT_EQ(rows[1].id, "10");
  EXPECT_EQ(rows[1].versions_behind, 2);
  EXPECT_DOUBLE_EQ(rows[1].heartbeat_age_s, 2.0);
  EXPECT_EQ(rows[2].role, "learner");
  EXPECT_EQ(rows[2].episodes, 99);
  EXPECT_EQ(rows[2].pid, 7);  // from discovery: TrainingStats names no process
  EXPECT_EQ(rows[2].host, "hostB");
  EXPECT_EQ(rows[3].role, "monitor");
  EXPECT_EQ(rows[3].state, "alive");
  EXPECT_LT(rows[3].heartbeat_age_s, 0);
}

TEST(ProcessTable, AProcessThatLeftDiscoveryStaysAsGone) {
  m::ProcessTable table;
  table.Observe(Status(4, rl::ACTOR_TRAINING, 0), 10.0);
  const auto rows = table.Rows({}, 25.0);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].state, "GONE (was TRAINING)");
  EXPECT_DOUBLE_EQ(rows[0].heartbeat_age_s, 15.0);
  std::ostringstream text;
  m::PrintProcessTable(rows, text);
  EXPECT_NE(text.str().find("15.0 s"), std::string::npos) << text.str();
}

// The learner's row says when its intake is closed, from the newest gate sample, and goes back
// to TRAINING when the gate opens; the gate alone makes no row and no heartbeat.
TEST(ProcessTable, TheLearnersRowShowsAClosedIntake) {
  m::ProcessTable table;
  rl::IngestGate gate;
  gate.open(false);
  gate.waiting_episodes(31);
  gate.gate_seq(4);
  table.Observe(gate);
  EXPECT_TRUE(table.Rows({}, 1.0).empty());

  rl::TrainingStats stats;
  table.Observe(stats, 10.0);
  auto rows = table.Rows({Peer("learner", 7)}, 11.0);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].state, "INTAKE CLOSED (31 waiting)");
  EXPECT_DOUBLE_EQ(rows[0].heartbeat_age_s, 1.0);  // TrainingStats' age, not the gate's
  std::ostringstream text;
  m::PrintProcessTable(rows, text);
  EXPECT_NE(text.str().find("INTAKE CLOSED (31 waiting)"), std::string::npos) << text.str();

  gate.open(true);
  gate.waiting_episodes(12);
  gate.gate_seq(5);
  table.Observe(gate);
  rows = table.Rows({Peer("learner", 7)}, 12.0);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].state, "TRAINING");

  // A learner restarted: its gate_seq starts again, and its first sample still counts.
  gate.open(false);
  gate.waiting_episodes(30);
  gate.gate_seq(1);
  table.Observe(gate);
  EXPECT_EQ(table.Rows({Peer("learner", 7)}, 13.0)[0].state, "INTAKE CLOSED (30 waiting)");
}

TEST(ProcessTable, TestbenchRolesComeFromTheirTopics) {
  m::ProcessTable table;
  tb::ManipulatorState state;
  state.mode(tb::MANIPULATOR_ESTOP);
  state.estop_latched(true);
  table.Observe(state, 1.0);
  tb::TrackingPoints lost;
  lost.tip_valid(false);
  lost.reason("no wire");
  table.Observe(lost, 1.0);
  tb::ManipulatorCommand teleop;
  teleop.source("teleop");
  table.Observe(teleop, 1.0);  // an operator, not the testbench
  const auto rows =
      table.Rows({Peer("manipulator", 1), Peer("tracker", 2), Peer("testbench", 3)}, 1.0);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].role, "manipulator");
  EXPECT_EQ(rows[0].state, "ESTOP (e-stop latched)");
  EXPECT_EQ(rows[1].role, "testbench");
  EXPECT_EQ(rows[1].state, "alive");
  EXPECT_EQ(rows[2].role, "tracker");
  EXPECT_EQ(rows[2].state, "LOST: no wire");
}

TEST(ProcessTable, DiscoverysHostWithItsAddressWinsOverTheHeartbeatsHostname) {
  m::ProcessTable table;
  table.Observe(Status(3, rl::ACTOR_TRAINING, 0), 10.0);  // hostname "hostB"
  auto peer = Peer("actor_worker:3", 1003);
  peer.host = "hostB@10.77.0.3";
  const auto rows = table.Rows({peer}, 11.0);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].host, "hostB@10.77.0.3");
  // Without discovery's host (a process that announces none), the heartbeat's stays.
  peer.host.clear();
  EXPECT_EQ(table.Rows({peer}, 11.0).at(0).host, "hostB");
}
