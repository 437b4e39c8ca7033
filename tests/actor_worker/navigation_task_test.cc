// NavigationTask against a scripted wire (exact frames, so every number is known): observation
// layout and normalisation, the tracking delay's interpolation, success, and the outcome
// classes; target sampling on the navigable centrelines.
#include "actor_worker/task/navigation_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "actor_worker/simulated/sim_wire_environment.h"
#include "idl/config/config_loader.h"
#include "tests/learner/learner_test_config.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::actor {
namespace {

using gw::learner::EpisodeOutcome;
using gw::learner::VectorF;

// Image plane = world (x, z) relative to the insertion point; the tip moves along +z by the
// translation command each step, the tracking points trail below it every 1 mm.
class ScriptedWire : public WireEnvironment {
 public:
  explicit ScriptedWire(const gw::sim::VesselTree& vessel) : vessel_(vessel) {}
  const gw::sim::VesselTree& vessel() const override { return vessel_; }
  Eigen::Vector2d ProjectToImage(const Eigen::Vector3d& p) const override {
    const Eigen::Vector3d& ins = vessel_.insertion().point_mm;
    return {p.x() - ins.x(), p.z() - ins.z()};
  }
  double DepthOf(const Eigen::Vector3d& p) const override {
    return p.y() - vessel_.insertion().point_mm.y();
  }
  gw::sim::ActionLimits limits() const override { return {6.28, 10.0}; }
  double control_period_s() const override { return 0.1; }
  const WireFrame& Reset() override {
    tip_ = vessel_.insertion().point_mm + Eigen::Vector3d(0, 0, 10);
    frame_.t_s = 0;
    frame_.inserted_mm = 10;
    frame_.base_angle_rad = 0;
    Fill();
    return frame_;
  }
  const WireFrame& Step(const gw::sim::Action& a) override {
    tip_.z() += a.translation_mm_s * 0.1;
    tip_.x() += a.rotation_rad_s * 0.1;  // a lateral move, to see the action in the image
    frame_.t_s += 0.1;
    frame_.inserted_mm += a.translation_mm_s * 0.1;
    frame_.base_angle_rad += a.rotation_rad_s * 0.1;
    Fill();
    return frame_;
  }
  int branch = 0;
  bool entangled = false;

 private:
  void Fill() {
    frame_.tracking_image_mm.clear();
    for (int k = 0; k < 8; ++k) {
      frame_.tracking_image_mm.push_back(ProjectToImage(tip_ - Eigen::Vector3d(0, 0, k)));
    }
    frame_.tip_mm = tip_;
    frame_.tip_branch = branch;
    frame_.entangled = entangled;
  }
  const gw::sim::VesselTree& vessel_;
  Eigen::Vector3d tip_ = Eigen::Vector3d::Zero();
  WireFrame frame_;
};

gw::config::TaskConfig Task(bool delay) {
  gw::config::TaskConfig t = gw::testing::DefaultLearnerConfig().task();
  t.mutable_tracking_delay()->set_enabled(delay);
  t.set_observe_manipulator(false);  // the paper's layout; one test below adds the manipulator
  return t;
}

class NavigationTaskTest : public ::testing::Test {
 protected:
  gw::sim::VesselTree vessel_{gw::sim::testing::YBifurcation(40)};
  ScriptedWire wire_{vessel_};
};

TEST_F(NavigationTaskTest, ObservationLayoutAndNormalisation) {
  NavigationTask task(Task(false), &wire_, 1);
  const gw::learner::EpisodeDims d = task.dims();
  EXPECT_EQ(d.observation, 3 * 5 * 2 + 2 * 2);
  EXPECT_EQ(d.goal_input, 2);
  EXPECT_EQ(d.goal, 3);
  EXPECT_EQ(d.action, 2);
  // The projected extent of the tree maps to [-1, 1] on both axes.
  gw::sim::Vec3 lo, hi;
  vessel_.Bounds(&lo, &hi);
  const Eigen::Vector2d a = task.NormalizeImage(wire_.ProjectToImage(lo));
  const Eigen::Vector2d b = task.NormalizeImage(wire_.ProjectToImage(hi));
  EXPECT_NEAR(a.x(), -1, 1e-9);
  EXPECT_NEAR(a.y(), -1, 1e-9);
  EXPECT_NEAR(b.x(), 1, 1e-9);
  EXPECT_NEAR(b.y(), 1, 1e-9);

  const Eigen::Vector3d target = vessel_.PointAlong(1, 40);
  GoalStep s = task.ResetWithTarget(target, 1);
  EXPECT_EQ(task.goal(), target.cast<float>());
  EXPECT_TRUE(
      task.goal_input().isApprox(task.NormalizeImage(wire_.ProjectToImage(target)).cast<float>()));
  VectorF action(2);
  action << 0.5f, 1.0f;
  s = task.Step(action);
  const VectorF& o = *s.observation;
  ASSERT_EQ(o.size(), d.observation);
  // Newest frame first: point k of this step is the tip minus k mm along z.
  const Eigen::Vector3d tip = task.frame().tip_mm;
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector2d expected =
        task.NormalizeImage(wire_.ProjectToImage(tip - Eigen::Vector3d(0, 0, k)));
    EXPECT_NEAR(o[2 * k], expected.x(), 1e-6);
    EXPECT_NEAR(o[2 * k + 1], expected.y(), 1e-6);
  }
  // The step before (the reset frame) follows; then the actions, newest first.
  const Eigen::Vector2d reset_tip = task.NormalizeImage(
      wire_.ProjectToImage(vessel_.insertion().point_mm + Eigen::Vector3d(0, 0, 10)));
  EXPECT_NEAR(o[10], reset_tip.x(), 1e-6);
  EXPECT_NEAR(o[11], reset_tip.y(), 1e-6);
  EXPECT_EQ(o[30], 0.5f);
  EXPECT_EQ(o[31], 1.0f);
  EXPECT_EQ(o[32], 0.0f);
  EXPECT_EQ(o[33], 0.0f);
  EXPECT_EQ(*s.achieved_goal, tip.cast<float>());
}

TEST_F(NavigationTaskTest, ManipulatorStateFollowsTheActionsUndelayed) {
  gw::config::TaskConfig t = Task(true);
  t.set_observe_manipulator(true);
  NavigationTask task(t, &wire_, 1);
  ASSERT_EQ(task.dims().observation, 3 * 5 * 2 + 2 * 2 + 3);
  task.ResetWithTarget(vessel_.PointAlong(1, 60), 1);
  VectorF action(2);
  action << 0.5f, 1.0f;  // 0.314 rad and 1 mm per 0.1 s step
  task.Step(action);
  const GoalStep s = task.Step(action);
  const VectorF& o = *s.observation;
  const double angle_rad = 2 * 0.5 * 6.28 * 0.1;
  const double extent_mm = task.image_half_extent_mm().maxCoeff();
  EXPECT_NEAR(o[34], std::cos(angle_rad), 1e-6);
  EXPECT_NEAR(o[35], std::sin(angle_rad), 1e-6);
  EXPECT_NEAR(o[36], 12.0 / extent_mm, 1e-6);
}

TEST_F(NavigationTaskTest, DepthDiagnosisAddsTheDepthsOfTipAndTarget) {
  gw::config::TaskConfig t = Task(false);
  t.set_observe_depth(true);
  NavigationTask task(t, &wire_, 1);
  ASSERT_EQ(task.dims().observation, 3 * 5 * 2 + 2 * 2 + 1);
  ASSERT_EQ(task.dims().goal_input, 3);
  // The tree's depth extent maps to [-1, 1].
  gw::sim::Vec3 lo, hi;
  vessel_.Bounds(&lo, &hi);
  const double insertion_y = vessel_.insertion().point_mm.y();
  EXPECT_NEAR(task.NormalizeDepth(lo.y() - insertion_y), -1, 1e-9);
  EXPECT_NEAR(task.NormalizeDepth(hi.y() - insertion_y), 1, 1e-9);

  // A target 1.5 mm behind the centreline: same image position, larger depth.
  const Eigen::Vector3d on_axis = vessel_.PointAlong(1, 40);
  const Eigen::Vector3d target = on_axis + Eigen::Vector3d(0, 1.5, 0);
  task.ResetWithTarget(target, 1);
  EXPECT_TRUE(task.goal_input().head<2>().isApprox(
      task.NormalizeImage(wire_.ProjectToImage(target)).cast<float>()));
  EXPECT_NEAR(task.goal_input()[2], task.NormalizeDepth(target.y() - insertion_y), 1e-6);
  EXPECT_GT(task.goal_input()[2], task.NormalizeDepth(on_axis.y() - insertion_y));

  VectorF push(2);
  push << 0.0f, 1.0f;
  const GoalStep s = task.Step(push);
  const double tip_depth = task.NormalizeDepth(task.frame().tip_mm.y() - insertion_y);
  EXPECT_NEAR((*s.observation)[34], tip_depth, 1e-6);
  EXPECT_NEAR((*s.achieved_goal_input)[2], tip_depth, 1e-6);
}

TEST_F(NavigationTaskTest, TrackingDelayInterpolatesBetweenFrames) {
  gw::config::TaskConfig t = Task(true);
  t.mutable_tracking_delay()->set_mean_s(0.05);  // half a 0.1 s step
  t.mutable_tracking_delay()->set_variance_s2(0);
  NavigationTask task(t, &wire_, 1);
  task.ResetWithTarget(vessel_.PointAlong(1, 60), 1);
  VectorF push(2);
  push << 0.0f, 1.0f;  // 1 mm per step along z
  task.Step(push);
  const GoalStep s = task.Step(push);
  // Observed tip: midway between the last two frames, 0.5 mm below the true tip.
  const Eigen::Vector3d tip = task.frame().tip_mm;
  const Eigen::Vector2d expected =
      task.NormalizeImage(wire_.ProjectToImage(tip - Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_NEAR((*s.observation)[1], expected.y(), 1e-6);
  // The reward uses the true tip, not the delayed one.
  EXPECT_EQ(*s.achieved_goal, tip.cast<float>());
}

TEST_F(NavigationTaskTest, TrackedFramesArriveInOrderUnderTheDefaultDelay) {
  // The default delay (the paper's 0.13 s mean, 0.1 s standard deviation) at a 0.1 s step: a
  // tip pushed up at 1 mm per step must never be observed lower than the step before. Drawn
  // afresh each step the delay reordered frames, the observed tip jumping back about one
  // step in six.
  const gw::config::TaskConfig t = Task(true);
  ASSERT_GT(t.tracking_delay().variance_s2(), 0);
  NavigationTask task(t, &wire_, 1);
  VectorF push(2);
  push << 0.0f, 1.0f;
  int backwards = 0, steps = 0;
  for (int episode = 0; episode < 10; ++episode) {
    // Far from the pushed tip's path, so no episode ends early.
    task.ResetWithTarget(vessel_.PointAlong(1, 70), 1);
    float last_z = -1e9f;
    for (int k = 0; k < 60; ++k, ++steps) {
      const GoalStep s = task.Step(push);
      const float z = (*s.observation)[1];  // the observed tip's image z, this frame
      backwards += z < last_z;
      last_z = z;
    }
  }
  EXPECT_EQ(backwards, 0) << "of " << steps << " steps";
}

TEST_F(NavigationTaskTest, SuccessWithinTheRadiusEndsTheEpisode) {
  NavigationTask task(Task(false), &wire_, 1);
  const Eigen::Vector3d start = vessel_.insertion().point_mm + Eigen::Vector3d(0, 0, 10);
  task.ResetWithTarget(start + Eigen::Vector3d(0, 0, 16), 0);
  VectorF push(2);
  push << 0.0f, 1.0f;
  GoalStep s = task.Step(push);  // 1 mm: 15 mm away, not within
  EXPECT_FALSE(s.reached);
  EXPECT_FALSE(s.done);
  s = task.Step(push);  // 14 mm
  EXPECT_TRUE(s.reached);
  EXPECT_TRUE(s.done);
  EXPECT_EQ(task.outcome(), EpisodeOutcome::kSuccess);
  EXPECT_EQ(task.reward().Reward(s.reached), 0.0f);
  EXPECT_EQ(task.reward().Reward(false), -1.0f);
}

TEST_F(NavigationTaskTest, OutcomeClassesAtTheStepLimit) {
  gw::config::TaskConfig t = Task(false);
  t.set_max_episode_steps(5);
  NavigationTask task(t, &wire_, 1);
  const int left = 1, right = 2, trunk = 0;
  VectorF still = VectorF::Zero(2);
  const auto run = [&](int tip_branch, bool entangled, int target_branch) {
    wire_.branch = tip_branch;
    wire_.entangled = false;
    task.ResetWithTarget(vessel_.PointAlong(target_branch, 70), target_branch);
    GoalStep s;
    for (int k = 0; k < 5; ++k) {
      wire_.entangled = entangled && k == 2;  // once is enough
      s = task.Step(still);
    }
    EXPECT_TRUE(s.done);
    return task.outcome();
  };
  EXPECT_EQ(run(right, false, left), EpisodeOutcome::kWrongBranch);
  EXPECT_EQ(run(trunk, false, left), EpisodeOutcome::kTimeout);  // the trunk leads there
  EXPECT_EQ(run(left, false, left), EpisodeOutcome::kTimeout);
  EXPECT_EQ(run(right, true, left), EpisodeOutcome::kEntanglement);
}

TEST_F(NavigationTaskTest, TargetsLieOnNavigableCentrelines) {
  gw::sim::VesselSpec spec = gw::sim::testing::YBifurcation(40);
  spec.branches[2].navigable = false;  // "right"
  const gw::sim::VesselTree vessel(spec);
  ScriptedWire wire(vessel);
  NavigationTask task(Task(false), &wire, 1);
  std::mt19937_64 rng(3);
  std::map<int, int> hits;
  for (int i = 0; i < 3000; ++i) {
    const auto [p, branch] = task.DrawTarget(&rng);
    ASSERT_NE(branch, 2);
    ++hits[branch];
    // On the centreline: the axis of its own branch passes through it.
    EXPECT_GT(vessel.QueryGlobal(p).margin_mm, vessel.branches()[branch].radii_mm[0] - 1e-6);
  }
  // Proportional to length: trunk 60 mm, left 80 mm.
  EXPECT_NEAR(static_cast<double>(hits[1]) / 3000, 80.0 / 140.0, 0.03);
  EXPECT_THROW(
      {
        gw::sim::VesselSpec none = gw::sim::testing::YBifurcation(40);
        for (auto& b : none.branches) b.navigable = false;
        const gw::sim::VesselTree v(none);
        ScriptedWire w(v);
        NavigationTask bad(Task(false), &w, 1);
      },
      std::invalid_argument);
}

// A simulated task whose tree the C-arm cannot see whole is refused before any episode: on the
// bench a tip outside the frame cannot be tracked, so training there would teach the policy to
// act on points the bench never delivers.
TEST(SimNavigationTask, ATreeLeavingTheFieldOfViewIsRefusedNamingTheBranch) {
  const gw::config::TaskConfig task = gw::testing::DefaultLearnerConfig().task();
  const gw::config::SimConfig sim = gw::sim::testing::DefaultSimConfig();  // 205 mm in view
  // 290 mm of tube ahead of the insertion: it does not fit.
  const gw::sim::VesselTree long_tube(gw::sim::testing::StraightTube(2, 300));
  try {
    MakeSimNavigationTask(task, sim, long_tube, 1);
    FAIL() << "a 290 mm tube fits into a 205 mm field of view";
  } catch (const gw::config::ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_NE(e.problems()[0].find("'tube' leaves the 205 x 205 mm field of view"),
              std::string::npos)
        << e.problems()[0];
  }
  // 170 mm (with the tube's radius and the 5 mm margin at both ends, 189 mm) does.
  const gw::sim::VesselTree shorter(gw::sim::testing::StraightTube(2, 180));
  EXPECT_NE(MakeSimNavigationTask(task, sim, shorter, 1), nullptr);
}

}  // namespace
}  // namespace gw::actor
