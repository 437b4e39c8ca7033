// BenchWireEnvironment over a bench made of the simulator itself (a perfect tracker without
// delay, an ideal manipulator): its frames, which are all the navigation task sees, are the
// simulator environment's, step for step; and the bench's failures (lost tracking, a manipulator
// that stops executing, a tracker without back-projection, a silent bench) end an episode with a
// reason.
#include "actor_worker/testbench/bench_wire_environment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "actor_worker/simulated/sim_wire_environment.h"
#include "tests/learner/learner_test_config.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::actor {
namespace {

// A bench whose frames are the simulator's own output: each NextFrame is one control step with
// the last commanded velocities. Scripted faults replace frames or the state.
class SimulatedBench : public BenchIo {
 public:
  SimulatedBench(const gw::config::SimConfig& sim, const gw::sim::VesselTree& vessel,
                 double period_s, gw::sim::ActionLimits limits)
      : vessel_(vessel), simulator_(sim, vessel, period_s, limits), period_s_(period_s) {}

  std::optional<TrackedFrame> NextFrame(std::chrono::milliseconds) override {
    if (silent_) return std::nullopt;
    const gw::sim::StepOutput& out = simulator_.Step(command_);
    TrackedFrame f;
    f.frame_seq = ++seq_;
    f.stamp_s = 1000 + seq_ * period_s_;
    f.tip_valid = invalid_frames_ == 0;
    if (invalid_frames_ > 0) {
      --invalid_frames_;
      f.reason = "tip lost in the scripted bench";
      return f;
    }
    f.points_image_mm = out.tracking_image_mm;
    if (back_projected_) f.points_world_mm = out.tracking_mm;
    // A tip that stands (a wire buckling behind it) while the insertion grows.
    if (frozen_tip_ && !held_.points_world_mm.empty()) {
      f.points_image_mm = held_.points_image_mm;
      f.points_world_mm = held_.points_world_mm;
    }
    held_ = f;
    f.tip_branch = out.tip_branch >= 0 ? vessel_.branches()[out.tip_branch].name : "";
    return f;
  }
  std::optional<BenchDeviceState> State() override {
    BenchDeviceState s;
    s.homed = true;
    s.moving_allowed = moving_allowed_;
    s.mode = moving_allowed_ ? "MOVING" : "FAULT";
    s.inserted_mm = simulator_.output().inserted_mm - 25;  // the carriage's home: 25 mm in
    s.rotation_rad = simulator_.output().rotation_rad;
    return s;
  }
  void SendVelocity(double v, double w) override { command_ = {w, v}; }
  void SendHome() override {}

  gw::sim::Simulator& simulator() { return simulator_; }
  int invalid_frames_ = 0;
  bool moving_allowed_ = true, back_projected_ = true, silent_ = false, frozen_tip_ = false;

 private:
  TrackedFrame held_;
  const gw::sim::VesselTree& vessel_;
  gw::sim::Simulator simulator_;
  double period_s_;
  gw::sim::Action command_;
  uint64_t seq_ = 0;
};

struct Rig {
  Rig()
      : vessel(gw::sim::testing::YBifurcation(40)),
        task_config(gw::testing::DefaultLearnerConfig().task()),
        sim(gw::sim::testing::DefaultSimConfig()),
        period_s(1.0 / task_config.control_frequency_hz()),
        limits{task_config.max_rotation_speed_rad_s(), task_config.max_translation_speed_mm_s()},
        bench(sim, vessel, period_s, limits) {
    BenchSettings s;
    s.control_period_s = period_s;
    s.limits = limits;
    s.wire_at_home_mm = 25;
    s.start_inserted_mm = sim.initial_inserted_length_mm();
    environment = std::make_unique<BenchWireEnvironment>(
        vessel, gw::sim::CArm(gw::sim::CArmFromConfig(sim.imaging(), vessel)), &bench, s);
  }
  gw::sim::VesselTree vessel;
  gw::config::TaskConfig task_config;
  gw::config::SimConfig sim;
  double period_s;
  gw::sim::ActionLimits limits;
  SimulatedBench bench;
  std::unique_ptr<BenchWireEnvironment> environment;
};

void ExpectSameFrame(const WireFrame& a, const WireFrame& b, const std::string& where) {
  ASSERT_EQ(a.tracking_image_mm.size(), b.tracking_image_mm.size()) << where;
  for (size_t k = 0; k < a.tracking_image_mm.size(); ++k)
    EXPECT_LT((a.tracking_image_mm[k] - b.tracking_image_mm[k]).norm(), 1e-9) << where;
  EXPECT_LT((a.tip_mm - b.tip_mm).norm(), 1e-9) << where;
  EXPECT_EQ(a.tip_branch, b.tip_branch) << where;
  EXPECT_NEAR(a.inserted_mm, b.inserted_mm, 1e-9) << where;
  EXPECT_NEAR(a.base_angle_rad, b.base_angle_rad, 1e-9) << where;
}

// The same frames as the simulator's environment, once both stand at the same instant: a
// bench's first frame comes a control period after the reset (time passes on a bench; the
// simulator's reset frame is its step 0), so the simulator takes that standing step too.
TEST(BenchWireEnvironment, ItsFramesAreTheSimulatorsFramesStepForStep) {
  Rig rig;
  SimWireEnvironment direct(rig.sim, rig.task_config, rig.vessel);
  const WireFrame bench_start = rig.environment->Reset();
  direct.Reset();
  ExpectSameFrame(bench_start, direct.Step({0, 0}), "reset");
  for (int k = 0; k < 25; ++k) {
    const gw::sim::Action action{0.6 * std::sin(0.3 * k) * rig.limits.max_rotation_rad_s,
                                 0.8 * rig.limits.max_translation_mm_s};  // turning, pushing
    const WireFrame bench = rig.environment->Step(action);
    ExpectSameFrame(bench, direct.Step(action), "step " + std::to_string(k));
    EXPECT_NEAR(bench.t_s, (k + 1) * rig.period_s, 1e-9);
  }
  EXPECT_GT(rig.bench.simulator().output().inserted_mm, 30);
  // The projections the task normalises with are the simulator's too.
  const Eigen::Vector3d p = rig.vessel.PointAlong(1, 20);
  EXPECT_LT((rig.environment->ProjectToImage(p) - direct.ProjectToImage(p)).norm(), 1e-12);
  EXPECT_NEAR(rig.environment->DepthOf(p), direct.DepthOf(p), 1e-12);
}

TEST(BenchWireEnvironment, ResetBringsTheWireBackToTheStartUntwisted) {
  Rig rig;
  rig.environment->Reset();
  for (int k = 0; k < 30; ++k) rig.environment->Step({2.0, 8.0});  // in and turning
  ASSERT_GT(rig.bench.simulator().output().inserted_mm, 45);
  const WireFrame& start = rig.environment->Reset();
  EXPECT_NEAR(rig.bench.simulator().output().inserted_mm, 25, 0.5 + 1e-9);
  EXPECT_NEAR(rig.bench.simulator().output().rotation_rad, 0, 0.05 + 1e-9);
  EXPECT_EQ(start.t_s, 0);
  EXPECT_NEAR(start.inserted_mm, 25, 0.5 + 1e-9);
}

TEST(BenchWireEnvironment, AnOperatorsStartMovesNothingAndCountsTheAngleFromThere) {
  Rig rig;
  rig.environment->Reset();
  for (int k = 0; k < 10; ++k) rig.environment->Step({2.0, 8.0});
  const double inserted_mm = rig.bench.simulator().output().inserted_mm;
  BenchSettings s;
  s.control_period_s = rig.period_s;
  s.limits = rig.limits;
  s.return_to_start = false;
  BenchWireEnvironment confirmed(
      rig.vessel, gw::sim::CArm(gw::sim::CArmFromConfig(rig.sim.imaging(), rig.vessel)), &rig.bench,
      s);
  const WireFrame& start = confirmed.Reset();
  EXPECT_NEAR(rig.bench.simulator().output().inserted_mm, inserted_mm, 0.5);  // not retracted
  EXPECT_NEAR(start.base_angle_rad, 0, 1e-9);  // the operator's start is the angle's zero
}

// Entanglement from the bench's own view: the simulator's stall rule on the encoder and the
// back-projected tip. A tip that stands while the insertion grows for 8 steps is entangled; the
// same pushing with a tip that moves is not.
TEST(BenchWireEnvironment, ATipThatStandsWhileTheWireGoesInIsAnEntanglement) {
  {
    Rig rig;
    rig.environment->Reset();
    bool entangled = false;
    for (int k = 0; k < 12; ++k) entangled = rig.environment->Step({0, 6.0}).entangled;
    EXPECT_FALSE(entangled);
  }
  Rig rig;
  rig.environment->Reset();
  rig.environment->Step({0, 6.0});
  rig.bench.frozen_tip_ = true;
  int first_entangled = -1;
  for (int k = 0; k < 12 && first_entangled < 0; ++k) {
    if (rig.environment->Step({0, 6.0}).entangled) first_entangled = k;
  }
  // Every frozen frame shows the tip of the frame before it: the 8th is the entanglement.
  EXPECT_EQ(first_entangled, 7);
  // And it stays entangled for the rest of the episode, even when the tip moves again.
  rig.bench.frozen_tip_ = false;
  EXPECT_TRUE(rig.environment->Step({0, 6.0}).entangled);
  EXPECT_FALSE(rig.environment->Reset().entangled);
}

TEST(BenchWireEnvironment, TheBenchsFailuresEndTheEpisodeWithTheirReason) {
  auto expect_error = [](Rig& rig, const std::string& words) {
    try {
      rig.environment->Step({0, 3});
      ADD_FAILURE() << "no error; expected: " << words;
    } catch (const EnvironmentError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  {
    Rig rig;
    rig.environment->Reset();
    rig.bench.invalid_frames_ = 5;  // 0.67 s without a tip: waited through
    EXPECT_NO_THROW(rig.environment->Step({0, 3}));
    rig.bench.invalid_frames_ = 100;  // beyond 2 s
    expect_error(rig, "tracking lost for 2.");
  }
  {
    Rig rig;
    rig.environment->Reset();
    rig.bench.moving_allowed_ = false;
    expect_error(rig, "the manipulator does not execute the policy's commands (FAULT)");
  }
  {
    Rig rig;
    rig.environment->Reset();
    rig.bench.back_projected_ = false;  // a tip the tracker cannot place: as if not tracked
    rig.bench.invalid_frames_ = 0;
    expect_error(rig, "no back-projection onto the vessel");
  }
  {
    Rig rig;  // a tracker that never back-projects has no vessel model, and is told so
    rig.bench.back_projected_ = false;
    try {
      rig.environment->Reset();
      ADD_FAILURE() << "no error";
    } catch (const EnvironmentError& e) {
      EXPECT_NE(std::string(e.what()).find("tracker config 'vessel'"), std::string::npos)
          << e.what();
    }
  }
  {
    Rig rig;
    rig.environment->Reset();
    rig.bench.silent_ = true;
    expect_error(rig, "no tracked frame for 1.00 s");
  }
}

}  // namespace
}  // namespace gw::actor
