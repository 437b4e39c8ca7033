// The default learner config of the source tree (deploy/config/learner.pbtxt), for tests that
// then shrink it to their problem.
#pragma once

#include <cstdlib>
#include <string>

#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"

namespace gw::testing {

inline gw::config::LearnerConfig DefaultLearnerConfig() {
  const char* source = std::getenv("GWNAV_SOURCE_DIR");
  gw::config::LearnerConfig config;
  gw::config::LoadConfigFile(std::string(source ? source : ".") + "/deploy/config/learner.pbtxt",
                             &config);
  return config;
}

// A small, fast config for toy tasks: 2 x 64 networks, small replay, frequent evaluation.
inline gw::config::LearnerConfig ToyLearnerConfig(int max_episode_steps) {
  gw::config::LearnerConfig c = DefaultLearnerConfig();
  c.mutable_task()->set_max_episode_steps(max_episode_steps);
  c.mutable_actor()->clear_hidden_units();
  c.mutable_critic()->clear_hidden_units();
  for (int i = 0; i < 2; ++i) {
    c.mutable_actor()->add_hidden_units(64);
    c.mutable_critic()->add_hidden_units(64);
  }
  c.mutable_ddpg()->set_batch_size(128);
  c.mutable_replay()->set_capacity(100000);
  c.mutable_replay()->set_min_size_to_sample(500);
  c.mutable_rate_limiter()->set_samples_per_insert(16);
  c.mutable_rate_limiter()->set_error_buffer(128 * 50);
  c.mutable_evaluation()->set_every_training_episodes(100);
  c.mutable_evaluation()->set_episodes(100);
  c.mutable_checkpoint()->set_every_s(1e9);
  c.mutable_checkpoint()->set_include_replay(true);
  c.set_publish_weights_every_updates(20);
  return c;
}

}  // namespace gw::testing
