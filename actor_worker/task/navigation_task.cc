#include "actor_worker/task/navigation_task.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "learner/learning/learner.h"
#include "learner/learning/uniform01.h"

namespace gw::actor {

using gw::learner::Uniform01;
namespace {

constexpr double kTrackerSpacingMm = 1.0;  // WireFrame's tracking point spacing
constexpr size_t kKeptFrames = 16;         // ~2 s at 7.5 Hz: far beyond any drawn delay

}  // namespace

NavigationTask::NavigationTask(const gw::config::TaskConfig& task,
                               std::unique_ptr<WireEnvironment> wire, uint64_t delay_seed)
    : NavigationTask(task, wire.get(), delay_seed) {
  owned_wire_ = std::move(wire);
}

NavigationTask::NavigationTask(const gw::config::TaskConfig& task, WireEnvironment* wire,
                               uint64_t delay_seed)
    : task_(task),
      wire_(wire),
      reward_{task.success_radius_mm(), task.step_reward(), task.success_reward()},
      delay_(task.tracking_delay(), delay_seed) {
  const gw::sim::VesselTree& vessel = wire_->vessel();
  double total = 0;
  for (int b = 0; b < static_cast<int>(vessel.branches().size()); ++b) {
    if (!vessel.branches()[b].navigable) continue;
    navigable_.push_back(b);
    total += vessel.BranchLength(b);
    cumulative_length_mm_.push_back(total);
  }
  if (navigable_.empty()) {
    throw std::invalid_argument("vessel '" + vessel.name() + "' has no navigable branch to target");
  }
  // Projected extent of every tube (centreline points +- radius), relative to the insertion;
  // the same along the viewing axis for observe_depth.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18), hi = -lo;
  double depth_lo = 1e18, depth_hi = -1e18;
  for (const gw::sim::BranchSpec& b : vessel.branches()) {
    for (size_t i = 0; i < b.points_mm.size(); ++i) {
      const Eigen::Vector2d p = wire_->ProjectToImage(b.points_mm[i]);
      lo = lo.cwiseMin(p - Eigen::Vector2d::Constant(b.radii_mm[i]));
      hi = hi.cwiseMax(p + Eigen::Vector2d::Constant(b.radii_mm[i]));
      const double depth = wire_->DepthOf(b.points_mm[i]);
      depth_lo = std::min(depth_lo, depth - b.radii_mm[i]);
      depth_hi = std::max(depth_hi, depth + b.radii_mm[i]);
    }
  }
  image_centre_mm_ = 0.5 * (lo + hi);
  image_half_extent_mm_ = (0.5 * (hi - lo)).cwiseMax(1.0);
  depth_centre_mm_ = 0.5 * (depth_lo + depth_hi);
  depth_half_extent_mm_ = std::max(1.0, 0.5 * (depth_hi - depth_lo));
  const gw::learner::EpisodeDims d = dims();
  observation_.setZero(d.observation);
  achieved_goal_input_.setZero(d.goal_input);
  achieved_goal_.setZero(d.goal);
  goal_input_.setZero(d.goal_input);
  goal_.setZero(d.goal);
}

gw::learner::EpisodeDims NavigationTask::dims() const {
  return gw::learner::TaskEpisodeDims(task_);
}

Eigen::Vector2d NavigationTask::NormalizeImage(const Eigen::Vector2d& p) const {
  return (p - image_centre_mm_).cwiseQuotient(image_half_extent_mm_);
}

double NavigationTask::NormalizeDepth(double depth_mm) const {
  return (depth_mm - depth_centre_mm_) / depth_half_extent_mm_;
}

std::string NavigationTask::goal_label() const {
  return target_branch_ >= 0 ? wire_->vessel().branches()[target_branch_].name : "";
}

std::pair<Eigen::Vector3d, int> NavigationTask::DrawTarget(std::mt19937_64* rng) const {
  const double s = Uniform01(rng) * cumulative_length_mm_.back();
  const size_t k = std::min<size_t>(
      std::upper_bound(cumulative_length_mm_.begin(), cumulative_length_mm_.end(), s) -
          cumulative_length_mm_.begin(),
      navigable_.size() - 1);
  const double before = k == 0 ? 0.0 : cumulative_length_mm_[k - 1];
  const int branch = navigable_[k];
  return {wire_->vessel().PointAlong(branch, s - before), branch};
}

GoalStep NavigationTask::Reset(std::mt19937_64* rng) {
  const auto [target, branch] = DrawTarget(rng);
  return ResetWithTarget(target, branch);
}

NavigationTask::TrackedFrame NavigationTask::Sample(const WireFrame& frame) const {
  TrackedFrame f{frame.t_s, {}};
  const int stride =
      std::max(1, static_cast<int>(std::lround(task_.tracking_spacing_mm() / kTrackerSpacingMm)));
  const auto& pts = frame.tracking_image_mm;
  for (int i = 0; i < task_.tracking_points(); ++i) {
    const size_t k = std::min(static_cast<size_t>(i * stride), pts.size() - 1);
    f.points_mm.push_back(pts.empty() ? Eigen::Vector2d::Zero() : pts[k]);
  }
  return f;
}

std::vector<Eigen::Vector2d> NavigationTask::Delayed(double t_s) {
  const double query = t_s - delay_.Next(t_s);
  const TrackedFrame& oldest = true_frames_.front();
  if (query <= oldest.t_s) return oldest.points_mm;
  for (size_t i = true_frames_.size() - 1; i > 0; --i) {
    const TrackedFrame& a = true_frames_[i - 1];
    const TrackedFrame& b = true_frames_[i];
    if (query >= a.t_s) {
      const double w =
          b.t_s > a.t_s ? std::clamp((query - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0) : 1.0;
      std::vector<Eigen::Vector2d> out(a.points_mm.size());
      for (size_t k = 0; k < out.size(); ++k)
        out[k] = (1 - w) * a.points_mm[k] + w * b.points_mm[k];
      return out;
    }
  }
  return oldest.points_mm;
}

GoalStep NavigationTask::ResetWithTarget(const Eigen::Vector3d& target_mm, int target_branch) {
  target_mm_ = target_mm;
  target_branch_ = target_branch;
  goal_ = target_mm.cast<float>();
  goal_input_.head<2>() = NormalizeImage(wire_->ProjectToImage(target_mm)).cast<float>();
  if (task_.observe_depth()) {
    goal_input_[2] = static_cast<float>(NormalizeDepth(wire_->DepthOf(target_mm)));
  }
  frame_ = &wire_->Reset();
  delay_.Reset();
  steps_ = 0;
  entangled_ = false;
  outcome_ = gw::learner::EpisodeOutcome::kTimeout;
  true_frames_.assign(1, Sample(*frame_));
  observed_.assign(task_.observation_history(), true_frames_.front().points_mm);
  last_actions_.assign(task_.action_history(), gw::learner::VectorF::Zero(2));
  return Finish(false);
}

GoalStep NavigationTask::Step(const gw::learner::VectorF& action) {
  if (action.size() != 2 || !action.allFinite()) {
    throw std::invalid_argument("NavigationTask::Step: the action must be 2 finite values");
  }
  const gw::learner::VectorF a = action.cwiseMax(-1.0f).cwiseMin(1.0f);
  const gw::sim::ActionLimits limits = wire_->limits();
  frame_ = &wire_->Step({a[0] * limits.max_rotation_rad_s, a[1] * limits.max_translation_mm_s});
  ++steps_;
  entangled_ = entangled_ || frame_->entangled;
  true_frames_.push_back(Sample(*frame_));
  if (true_frames_.size() > kKeptFrames) true_frames_.pop_front();
  observed_.push_front(Delayed(frame_->t_s));
  observed_.pop_back();
  if (!last_actions_.empty()) {
    last_actions_.push_front(a);
    last_actions_.pop_back();
  }
  const gw::learner::VectorF tip = frame_->tip_mm.cast<float>();
  return Finish(reward_.Reached(tip, goal_));
}

GoalStep NavigationTask::Finish(bool reached) {
  int k = 0;
  for (const auto& points : observed_) {
    for (const Eigen::Vector2d& p : points) {
      observation_.segment<2>(k) = NormalizeImage(p).cast<float>();
      k += 2;
    }
  }
  for (const gw::learner::VectorF& a : last_actions_) {
    observation_.segment<2>(k) = a;
    k += 2;
  }
  if (task_.observe_manipulator()) {
    // Inserted length in the same scale as the image coordinates: 0 at the insertion point,
    // 1 at the larger half extent of the projected tree.
    observation_[k++] = static_cast<float>(std::cos(frame_->base_angle_rad));
    observation_[k++] = static_cast<float>(std::sin(frame_->base_angle_rad));
    observation_[k++] = static_cast<float>(frame_->inserted_mm / image_half_extent_mm_.maxCoeff());
  }
  achieved_goal_ = frame_->tip_mm.cast<float>();
  achieved_goal_input_.head<2>() =
      NormalizeImage(wire_->ProjectToImage(frame_->tip_mm)).cast<float>();
  if (task_.observe_depth()) {
    const float tip_depth = static_cast<float>(NormalizeDepth(wire_->DepthOf(frame_->tip_mm)));
    observation_[k++] = tip_depth;
    achieved_goal_input_[2] = tip_depth;
  }
  const bool done = reached || steps_ >= task_.max_episode_steps();
  if (done) {
    const gw::sim::VesselTree& vessel = wire_->vessel();
    if (reached) {
      outcome_ = gw::learner::EpisodeOutcome::kSuccess;
    } else if (entangled_) {
      outcome_ = gw::learner::EpisodeOutcome::kEntanglement;
    } else if (frame_->tip_branch >= 0 && target_branch_ >= 0 &&
               !vessel.IsAncestorOrSelf(frame_->tip_branch, target_branch_)) {
      outcome_ = gw::learner::EpisodeOutcome::kWrongBranch;
    } else {
      outcome_ = gw::learner::EpisodeOutcome::kTimeout;
    }
  }
  return {&observation_, &achieved_goal_input_, &achieved_goal_, reached, done};
}

}  // namespace gw::actor
