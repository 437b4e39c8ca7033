#include "learner/learning/learner.h"

#include <algorithm>
#include <stdexcept>

#include "learner/learning/uniform01.h"

namespace gw::learner {

GoalReward GoalRewardFor(const gw::config::TaskConfig& task) {
  return {task.success_radius_mm(), task.step_reward(), task.success_reward()};
}

EpisodeDims TaskEpisodeDims(const gw::config::TaskConfig& task) {
  const int tracking = task.observation_history() * task.tracking_points() * 2;
  const int manipulator = task.observe_manipulator() ? 3 : 0;
  const int depth = task.observe_depth() ? 1 : 0;
  return {tracking + 2 * task.action_history() + manipulator + depth, 2 + depth, 3, 2};
}

void TaskActionLimits(const gw::config::TaskConfig& task, VectorF* low, VectorF* high) {
  *high = VectorF(2);
  (*high) << static_cast<float>(task.max_rotation_speed_rad_s()),
      static_cast<float>(task.max_translation_speed_mm_s());
  *low = -*high;
}

Learner::Learner(const gw::config::LearnerConfig& config, const EpisodeDims& dims,
                 const VectorF& action_low, const VectorF& action_high)
    : config_(config),
      dims_(dims),
      action_low_(action_low),
      action_high_(action_high),
      ddpg_(DdpgSettings::FromConfig(config), dims, config.seed()),
      replay_(dims, config.replay().capacity()),
      sampler_(config.her().strategy(), config.her().replay_k(), GoalRewardFor(config.task()),
               std::max(1, config.ddpg().return_steps()), ddpg_.settings().gamma),
      rate_limiter_(config.rate_limiter().samples_per_insert(),
                    config.replay().min_size_to_sample(), config.rate_limiter().error_buffer()),
      rng_(config.seed() ^ 0x9E3779B97F4A7C15ull) {
  if (action_low.size() != dims.action || action_high.size() != dims.action) {
    throw std::invalid_argument("Learner: action limits do not match the action dimension");
  }
  batch_.Resize(dims, config.ddpg().batch_size());
  Publish();
}

bool Learner::AdmitInsert(int64_t transitions, std::chrono::milliseconds timeout) {
  return rate_limiter_.AwaitInsert(transitions, timeout);
}

void Learner::Cancel() { rate_limiter_.Cancel(); }

std::string Learner::Ingest(const Episode& episode) {
  std::string error = CheckEpisode(episode, dims_);
  if (error.empty() && episode.transitions() + 1 > config_.replay().capacity()) {
    error = "episode longer than the replay capacity";
  }
  if (!error.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.rejected_episodes;
    return error;
  }
  replay_.Insert(episode);
  // Normaliser statistics over what training will see: the observations, and the goals as the
  // HER sampler would draw them for this episode's transitions (the baseline's choice).
  ddpg_.observation_normalizer().Update(episode.observations);
  const int t_count = episode.transitions();
  MatrixF goals(dims_.goal_input, t_count);
  const double p = sampler_.relabel_probability();
  for (int t = 0; t < t_count; ++t) {
    const double u = Uniform01(&rng_);
    if (u < p) {
      const double v = Uniform01(&rng_);
      const int future = t + 1 + static_cast<int>(v * (t_count - t));
      goals.col(t) = episode.achieved_goal_inputs.col(future);
    } else {
      goals.col(t) = episode.goal_input;
    }
  }
  ddpg_.goal_normalizer().Update(goals);
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.ingested_episodes;
  counters_.ingested_transitions += t_count;
  return "";
}

bool Learner::CanUpdate() const {
  return replay_.live_transitions() > 0 && rate_limiter_.CanSample(batch_.size());
}

std::optional<UpdateStats> Learner::Update(std::chrono::milliseconds timeout) {
  if (replay_.live_transitions() == 0) return std::nullopt;
  if (!rate_limiter_.AwaitSample(batch_.size(), timeout)) return std::nullopt;
  sampler_.Sample(replay_, &rng_, &batch_);
  const UpdateStats stats = ddpg_.Update(batch_);
  bool publish = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.updates = ddpg_.updates();
    publish = counters_.updates % config_.publish_weights_every_updates() == 0;
  }
  if (publish) Publish();
  return stats;
}

void Learner::Publish() {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.policy_version += policy_ ? 1 : 0;
  auto snapshot = std::make_shared<PolicySnapshot>(
      ddpg_.Snapshot(counters_.policy_version, action_low_, action_high_));
  policy_ = std::move(snapshot);
}

std::shared_ptr<const PolicySnapshot> Learner::CurrentPolicy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return policy_;
}

LearnerCounters Learner::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

void Learner::RestoreCounters(const LearnerCounters& counters) {
  ddpg_.set_updates(counters.updates);
  std::lock_guard<std::mutex> lock(mutex_);
  counters_ = counters;
  policy_ = std::make_shared<PolicySnapshot>(
      ddpg_.Snapshot(counters_.policy_version, action_low_, action_high_));
}

}  // namespace gw::learner
