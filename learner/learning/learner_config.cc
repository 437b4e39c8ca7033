#include "learner/learning/learner_config.h"

namespace gw::learner {

void CheckLearnerConfig(const gw::config::LearnerConfig& config,
                        gw::config::ConfigChecker& checker) {
  const auto& replay = config.replay();
  checker.Expect(replay.min_size_to_sample() <= replay.capacity(), "replay.min_size_to_sample",
                 "must not exceed replay.capacity (" + std::to_string(replay.capacity()) + ")");
  checker.Expect(config.ddpg().batch_size() <= replay.capacity(), "ddpg.batch_size",
                 "must not exceed replay.capacity (" + std::to_string(replay.capacity()) + ")");
  const bool relabels = config.her().strategy() != gw::config::HerConfig::NONE;
  checker.Expect(relabels || config.her().replay_k() == 0, "her.replay_k",
                 "must be 0 when her.strategy is NONE");
  checker.Expect(!relabels || config.her().replay_k() > 0, "her.replay_k",
                 "must be > 0 when her.strategy relabels goals");
}

}  // namespace gw::learner
