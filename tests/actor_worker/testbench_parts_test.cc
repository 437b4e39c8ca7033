// The testbench's parts that read files: the ONNX policy (OpenCV dnn gives our forward pass's
// actions, and a model of another width is refused), the targets file (every bad line named),
// and the twin's truth (the true outcome by the task's rules) and latency join.
#include <gtest/gtest.h>

#include <fstream>

#include "actor_worker/testbench/bench_targets.h"
#include "actor_worker/testbench/onnx_action_source.h"
#include "actor_worker/testbench/twin_record.h"
#include "learner/learning/onnx_export.h"
#include "tests/sim_core/sim_fixtures.h"
#include "tests/support/child_process.h"

namespace gw::actor {
namespace {

gw::learner::PolicySnapshot Snapshot(int observation, int goal) {
  std::mt19937_64 rng(3);
  gw::learner::PolicySnapshot s;
  s.version = 12;
  s.actor_shape = {observation + goal, {32, 32}, 2, gw::learner::OutputActivation::kTanh};
  gw::learner::Mlp actor(s.actor_shape, &rng);
  s.actor_parameters = actor.parameters();
  s.observation_mean = 0.1f * gw::learner::VectorF::Random(observation);
  s.observation_std = gw::learner::VectorF::Constant(observation, 0.7f);
  s.goal_mean = gw::learner::VectorF::Zero(goal);
  s.goal_std = gw::learner::VectorF::Ones(goal);
  s.action_low = gw::learner::VectorF(2);
  s.action_low << -6.28f, -10.0f;
  s.action_high = -s.action_low;
  return s;
}

TEST(OnnxActionSource, GivesThePolicysActionsAndRefusesAnotherWidth) {
  const std::string dir = gw::testing::MakeTempDir("onnx_source");
  const auto snapshot = Snapshot(37, 2);
  gw::learner::ExportPolicyOnnx(snapshot, dir + "/p.onnx", "gwnav actor, policy version 12");
  OnnxActionSource onnx(dir + "/p.onnx", 39, {6.28, 10});
  EXPECT_EQ(onnx.version(), 12);
  PolicyActionSource ours(snapshot, "ours");
  for (int trial = 0; trial < 20; ++trial) {
    const gw::learner::VectorF o = gw::learner::VectorF::Random(37),
                               g = gw::learner::VectorF::Random(2);
    const gw::learner::VectorF a = onnx.Act(o, g), b = ours.Act(o, g);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-5);
  }
  try {
    OnnxActionSource wrong(dir + "/p.onnx", 36, {6.28, 10});
    ADD_FAILURE() << "a model of another width was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not take 36 inputs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OnnxActionSource(dir + "/none.onnx", 39, {6.28, 10}), std::runtime_error);
}

TEST(TargetsCsv, ReadsGoodLinesAndNamesEveryBadOne) {
  const gw::sim::VesselTree vessel(gw::sim::testing::YBifurcation(40));
  const std::string dir = gw::testing::MakeTempDir("targets_csv");
  const auto drawn = DrawEvaluationTargets(vessel, 2, 1);
  WriteTargetsCsv(drawn, vessel, dir + "/t.csv");
  const auto read = ReadTargetsCsv(dir + "/t.csv", vessel);
  ASSERT_EQ(read.size(), drawn.size());
  for (size_t k = 0; k < read.size(); ++k) {
    EXPECT_EQ(read[k].target_branch, drawn[k].target_branch);
    EXPECT_EQ(read[k].main_branch, drawn[k].main_branch);
    EXPECT_LT((read[k].point_mm - drawn[k].point_mm).norm(), 1e-9);
  }
  const std::string inside = vessel.branches()[1].name;
  const Eigen::Vector3d p = vessel.PointAlong(1, 10);
  auto expect_error = [&](const std::string& body, const std::string& words) {
    std::ofstream(dir + "/bad.csv") << body;
    try {
      ReadTargetsCsv(dir + "/bad.csv", vessel);
      ADD_FAILURE() << "no error for: " << body;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const std::string good = inside + "," + std::to_string(p.x()) + "," + std::to_string(p.y()) +
                           "," + std::to_string(p.z()) + "\n";
  expect_error("branch,x,y,z\n" + good, ":1: expected the header");
  expect_error("branch,x_mm,y_mm,z_mm\n" + good + "nowhere,0,0,0\n", ":3: no branch 'nowhere'");
  expect_error("branch,x_mm,y_mm,z_mm\n" + inside + ",1e9,0,0\n", ":2: the point lies outside");
  expect_error("branch,x_mm,y_mm,z_mm\n" + inside + ",a,0,0\n", ":2: coordinates must be finite");
  expect_error("branch,x_mm,y_mm,z_mm\n" + inside + ",0,0\n", ":2: expected 4 fields");
  expect_error("branch,x_mm,y_mm,z_mm\n", "no targets");
}

TEST(TwinRecord, TheTruthJudgesByTheTasksRulesAndTheLatencyJoinsTheDeviceLog) {
  const gw::sim::VesselTree vessel(gw::sim::testing::YBifurcation(40));
  const int left = 1, right = 2;
  EvaluatedTrajectory t;
  t.target_branch = left;
  t.target_mm = vessel.PointAlong(left, 20);
  std::map<uint64_t, TwinTruthRow> truth;
  auto row = [&](uint64_t seq, const Eigen::Vector3d& tip, int branch, bool entangled) {
    truth[seq] = {seq, 1000.0 + seq, tip, vessel.branches()[branch].name, entangled, 0};
  };
  row(1, vessel.PointAlong(0, 10), 0, false);
  row(2, t.target_mm + Eigen::Vector3d(0, 0, 3), left, false);
  EXPECT_EQ(TrueOutcome(truth, vessel, t, 1, 2, 15), gw::learner::EpisodeOutcome::kSuccess);
  row(3, vessel.PointAlong(right, 30), right, false);
  EXPECT_EQ(TrueOutcome(truth, vessel, t, 1, 3, 15), gw::learner::EpisodeOutcome::kWrongBranch);
  row(4, vessel.PointAlong(0, 5), 0, false);
  EXPECT_EQ(TrueOutcome(truth, vessel, t, 1, 4, 15), gw::learner::EpisodeOutcome::kTimeout);
  truth[3].entangled = true;
  EXPECT_EQ(TrueOutcome(truth, vessel, t, 1, 4, 15), gw::learner::EpisodeOutcome::kEntanglement);
  EXPECT_EQ(TrueOutcome(truth, vessel, t, 1, 99, 15), std::nullopt);

  // Latency. The agent ramps its set-points, so a command's first frame on the device lies on
  // the way from the speed before towards the command; its values come at the ramp's end.
  // A repeated command, and one the device already follows, are left out.
  std::vector<BenchStepRecord> steps(4);
  for (int k = 0; k < 4; ++k) {
    steps[k].frame_seq = static_cast<uint64_t>(k + 1);
    steps[k].frame_stamp_s = 100.0 + k;
    steps[k].command_sent_s = 100.05 + k;
  }
  steps[0].translation_mm_s = steps[1].translation_mm_s = 5;  // the same command twice
  steps[2].translation_mm_s = 4;
  steps[3].translation_mm_s = 3;  // what the device already follows
  truth.clear();
  for (uint64_t k = 1; k <= 4; ++k) truth[k] = {k, 0, {}, "", false, 100.0 + (k - 1) + 0.03};
  const std::vector<TwinDeviceRow> device = {
      {99.90, 0, 0},                                       // standing before the first command
      {100.055, -0.5, 0},                                  // away from the command: not its frame
      {100.06, 0.5, 0},   {100.10, 3, 0}, {100.15, 5, 0},  // its ramp, then its values
      {102.03, 5, 0},                                      // a keepalive before the next send
      {102.07, 4.5, 0},   {102.08, 4, 0},                  // the next command's ramp
      {102.60, 3, 0}};                                     // the device follows 3 before step 3
  const LoopLatencies l = DeviceLatencies(steps, device, truth);
  ASSERT_EQ(l.acquired_to_device_s.size(), 2u);
  EXPECT_NEAR(l.acquired_to_device_s[0], 0.06, 1e-9);
  EXPECT_NEAR(l.acquired_to_device_s[1], 0.07, 1e-9);
  ASSERT_EQ(l.published_to_device_s.size(), 2u);
  EXPECT_NEAR(l.published_to_device_s[0], 0.03, 1e-9);
  ASSERT_EQ(l.acquired_to_setpoint_s.size(), 2u);
  EXPECT_NEAR(l.acquired_to_setpoint_s[0], 0.15, 1e-9);
  EXPECT_NEAR(l.acquired_to_setpoint_s[1], 0.08, 1e-9);
}

}  // namespace
}  // namespace gw::actor
