#include "learner/learning/her_sampler.h"

#include <stdexcept>

#include "learner/learning/uniform01.h"

namespace gw::learner {

void TransitionBatch::Resize(const EpisodeDims& d, int b) {
  observations.resize(d.observation, b);
  next_observations.resize(d.observation, b);
  goal_inputs.resize(d.goal_input, b);
  actions.resize(d.action, b);
  rewards.resize(1, b);
  terminals.resize(1, b);
  discounts.resize(1, b);
  next_achieved_goals.resize(d.goal, b);
  goals.resize(d.goal, b);
}

HerSampler::HerSampler(gw::config::HerConfig::Strategy strategy, int replay_k, GoalReward reward,
                       int return_steps, double gamma)
    : strategy_(strategy),
      reward_(reward),
      return_steps_(return_steps),
      gamma_(static_cast<float>(gamma)) {
  if (replay_k < 0) throw std::invalid_argument("HER replay_k must be >= 0");
  if (return_steps < 1) throw std::invalid_argument("HER return_steps must be >= 1");
  if (!(gamma >= 0 && gamma < 1)) throw std::invalid_argument("HER gamma must be in [0, 1)");
  relabel_probability_ =
      strategy == gw::config::HerConfig::NONE ? 0.0 : 1.0 - 1.0 / (1.0 + replay_k);
}

void HerSampler::Sample(const ReplayBuffer& buffer, std::mt19937_64* rng,
                        TransitionBatch* batch) const {
  buffer.Read([&](const ReplayStorage& s) {
    if (s.live_transitions < 1) throw std::logic_error("HerSampler: the replay is empty");
    for (int i = 0; i < batch->size(); ++i) {
      // A uniform live transition: a uniform slot that starts a transition. The rejection
      // rate is the share of final slots and of the unused tail (small once filled).
      int64_t slot = 0;
      for (;;) {
        slot = static_cast<int64_t>(Uniform01(rng) * static_cast<double>(s.high_water));
        const int32_t transitions = s.episode_transitions[slot];
        if (transitions > 0 && slot - s.episode_start[slot] < transitions) break;
      }
      const int64_t start = s.episode_start[slot];
      const int32_t episode_transitions = s.episode_transitions[slot];
      const int64_t t = slot - start;
      batch->observations.col(i) = s.observations.col(slot);
      batch->actions.col(i) = s.actions.col(slot);
      int64_t goal_slot = -1;  // -1: the episode's own goal
      if (relabel_probability_ > 0 && Uniform01(rng) < relabel_probability_) {
        if (strategy_ == gw::config::HerConfig::FINAL) {
          goal_slot = start + episode_transitions;
        } else {
          const int64_t remaining = episode_transitions - t;  // steps t+1..T
          goal_slot = slot + 1 + static_cast<int64_t>(Uniform01(rng) * remaining);
        }
      }
      if (goal_slot >= 0) {
        batch->goal_inputs.col(i) = s.achieved_goal_inputs.col(goal_slot);
        batch->goals.col(i) = s.achieved_goals.col(goal_slot);
      } else {
        batch->goal_inputs.col(i) = s.goal_inputs.col(slot);
        batch->goals.col(i) = s.goals.col(slot);
      }
      // Up to n rewards, stopping where the goal is reached or the episode ends.
      const int64_t final_slot = start + episode_transitions;
      float discounted_return = 0, discount = 1;
      bool reached = false;
      int64_t next = slot;
      for (int k = 0; k < return_steps_; ++k) {
        next = slot + 1 + k;
        reached = reward_.Reached(s.achieved_goals.col(next), batch->goals.col(i));
        discounted_return += discount * reward_.Reward(reached);
        discount *= gamma_;
        if (reached || next == final_slot) break;
      }
      batch->next_observations.col(i) = s.observations.col(next);
      batch->next_achieved_goals.col(i) = s.achieved_goals.col(next);
      batch->rewards(0, i) = discounted_return;
      batch->terminals(0, i) = reached ? 1.0f : 0.0f;
      batch->discounts(0, i) = reached ? 0.0f : discount;
    }
  });
}

}  // namespace gw::learner
