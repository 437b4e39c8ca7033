// NavigationTask: the paper's task (docs/architecture.md, section 3; Karstensen et al., IJCARS
// 2022) over a WireEnvironment.
//
//  - Target: a point drawn uniformly along the centrelines of the navigable branches (a branch
//    with probability proportional to its length, then a uniform arc length).
//  - Success: the 3-D tip within success_radius_mm of the target (GoalReward); the episode ends
//    there or after max_episode_steps. Reward: step_reward per step, + success_reward on success.
//  - Observation (width (H * P + A) * 2, + 3 with observe_manipulator): the P tracking points
//    (tip first, tracking_spacing_mm apart) of this step and the H - 1 steps before it as the
//    tracker delivered them, i.e. each delayed by that step's tracking delay, (x, z) on
//    the image plane relative to the insertion point; then the last A actions ([-1, 1]); then,
//    if asked, the manipulator's base angle as (cos, sin) and its inserted length over the
//    larger half extent (undelayed: the manipulator reads its own encoders); then, with the
//    observe_depth diagnosis, the tip's depth along the viewing axis (true, undelayed).
//  - Goal input: the target projected to the image plane the same way; achieved goal input:
//    the tip, projected the same way (so a relabelled goal is exactly a target that lay there);
//    with observe_depth both get their depth as a third value.
//  - Normalisation of image coordinates to [-1, 1]: (0, 0) is the centre of the vessel tree's
//    projected extent, +-1 its edges (per axis).
//  - Tracking delay (tracking_delay.h): each step's delay has the marginal normal(mean_s,
//    variance_s2) clipped at 0, correlated from step to step, and frames stay in order; the
//    delayed frame is interpolated linearly between the two control steps around it (clamped
//    to the episode's first frame). Off: the current frame.
//  - Outcome: success; else entanglement if the wire entangled during the episode; else wrong
//    branch if the tip ends in a branch that does not lead to the target; else timeout.
#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "actor_worker/task/goal_environment.h"
#include "actor_worker/task/tracking_delay.h"
#include "actor_worker/task/wire_environment.h"
#include "idl/config/sim.pb.h"
#include "idl/config/task.pb.h"

namespace gw::actor {

class NavigationTask : public GoalEnvironment {
 public:
  // The wire environment must outlive the task. Throws std::invalid_argument if the vessel
  // has no navigable branch.
  NavigationTask(const gw::config::TaskConfig& task, WireEnvironment* wire, uint64_t delay_seed);
  // The same, owning its wire environment.
  NavigationTask(const gw::config::TaskConfig& task, std::unique_ptr<WireEnvironment> wire,
                 uint64_t delay_seed);

  gw::learner::EpisodeDims dims() const override;
  gw::learner::GoalReward reward() const override { return reward_; }
  int max_episode_steps() const override { return task_.max_episode_steps(); }
  GoalStep Reset(std::mt19937_64* rng) override;
  GoalStep Step(const gw::learner::VectorF& action) override;
  const gw::learner::VectorF& goal_input() const override { return goal_input_; }
  const gw::learner::VectorF& goal() const override { return goal_; }
  gw::learner::EpisodeOutcome outcome() const override { return outcome_; }
  std::string goal_label() const override;

  // Resets with a given target (evaluation per branch).
  GoalStep ResetWithTarget(const Eigen::Vector3d& target_mm, int target_branch);
  // A target drawn as Reset() draws it.
  std::pair<Eigen::Vector3d, int> DrawTarget(std::mt19937_64* rng) const;

  const WireFrame& frame() const { return *frame_; }
  const gw::sim::VesselTree& vessel() const { return wire_->vessel(); }
  double control_period_s() const { return wire_->control_period_s(); }
  int target_branch() const { return target_branch_; }
  const Eigen::Vector3d& target_mm() const { return target_mm_; }
  int steps() const { return steps_; }
  // Image-plane mm -> normalised [-1, 1] coordinates, and the constants behind it.
  Eigen::Vector2d NormalizeImage(const Eigen::Vector2d& p_image_mm) const;
  const Eigen::Vector2d& image_centre_mm() const { return image_centre_mm_; }
  const Eigen::Vector2d& image_half_extent_mm() const { return image_half_extent_mm_; }
  // Depth (mm from the insertion point, WireEnvironment::DepthOf) -> normalised [-1, 1] over
  // the tree's depth extent; only observe_depth uses it.
  double NormalizeDepth(double depth_mm) const;

 private:
  struct TrackedFrame {
    double t_s;
    std::vector<Eigen::Vector2d> points_mm;  // P points, tracking spacing apart
  };
  TrackedFrame Sample(const WireFrame& frame) const;
  std::vector<Eigen::Vector2d> Delayed(double t_s);
  GoalStep Finish(bool reached);

  gw::config::TaskConfig task_;
  std::unique_ptr<WireEnvironment> owned_wire_;
  WireEnvironment* wire_;
  gw::learner::GoalReward reward_;
  TrackingDelay delay_;
  std::vector<int> navigable_;
  std::vector<double> cumulative_length_mm_;
  Eigen::Vector2d image_centre_mm_, image_half_extent_mm_;
  double depth_centre_mm_ = 0, depth_half_extent_mm_ = 1;

  const WireFrame* frame_ = nullptr;
  std::deque<TrackedFrame> true_frames_;               // recent frames, newest last
  std::deque<std::vector<Eigen::Vector2d>> observed_;  // delayed frames, newest first
  std::deque<gw::learner::VectorF> last_actions_;      // newest first
  gw::learner::VectorF observation_, achieved_goal_input_, achieved_goal_, goal_input_, goal_;
  Eigen::Vector3d target_mm_ = Eigen::Vector3d::Zero();
  int target_branch_ = -1;
  int steps_ = 0;
  bool entangled_ = false;
  gw::learner::EpisodeOutcome outcome_ = gw::learner::EpisodeOutcome::kTimeout;
};

}  // namespace gw::actor
