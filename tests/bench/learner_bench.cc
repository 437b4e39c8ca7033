// learner_bench: the learner's hot paths on one core with the default networks (actor and
// critic 3 x 256 ReLU) and the dimensions of the default navigation task (TaskEpisodeDims of
// deploy/config/learner.pbtxt: observation 37, goal 2 + 3, action 2). Prints one JSON object:
//   updates_per_s        DDPG updates at batch 256 (HER sampling, target computation, critic and
//                        actor steps, Polyak as configured) per second
//   updates_per_s_polyak_every_update  the same with a Polyak step after every update
//   inference_us         Policy::Act at batch 1 (normalisation + actor forward), microseconds
//   forward_batch_us     actor forward at batch 256, microseconds
// Usage: learner_bench [--seconds S]
#include <chrono>
#include <cstdio>
#include <iostream>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/process_config.h"
#include "idl/config/config_loader.h"
#include "learner/learning/learner.h"
#include "tests/bench/random_episode.h"

namespace {

using Clock = std::chrono::steady_clock;
using gw::learner::VectorF;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

double UpdatesPerSecond(gw::config::LearnerConfig config, double seconds) {
  config.mutable_replay()->set_capacity(200000);
  config.mutable_rate_limiter()->set_error_buffer(1e12);  // measure the learner, not the limiter
  const gw::learner::EpisodeDims dims = gw::learner::TaskEpisodeDims(config.task());
  gw::learner::Learner learner(config, dims, VectorF::Constant(dims.action, -1),
                               VectorF::Constant(dims.action, 1));
  for (int i = 0; i < 100; ++i) {
    const auto e = gw::bench::RandomEpisode(dims, 300);
    learner.AdmitInsert(e.transitions(), std::chrono::milliseconds(10));
    learner.Ingest(e);
  }
  for (int i = 0; i < 20; ++i) learner.Update(std::chrono::milliseconds(10));  // warm-up
  int64_t n = 0;
  const auto t0 = Clock::now();
  while (Seconds(Clock::now() - t0) < seconds) {
    for (int i = 0; i < 10; ++i) n += learner.Update(std::chrono::milliseconds(10)).has_value();
  }
  return n / Seconds(Clock::now() - t0);
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("learner_bench", "Learner hot paths on one core; prints JSON.");
  cli.AddFlag("seconds", "S", "measuring time per figure", "5");
  try {
    if (!cli.Parse(argc, argv)) {
      std::cout << cli.Usage();
      return 0;
    }
    const double seconds = cli.GetDouble("seconds");
    gw::config::LearnerConfig config;
    gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("learner"), &config);

    const double updates_per_s = UpdatesPerSecond(config, seconds);
    gw::config::LearnerConfig every = config;
    every.mutable_ddpg()->set_target_update_every_updates(1);
    const double updates_every = UpdatesPerSecond(every, seconds);

    const gw::learner::EpisodeDims dims = gw::learner::TaskEpisodeDims(config.task());
    gw::learner::Learner learner(config, dims, VectorF::Constant(dims.action, -1),
                                 VectorF::Constant(dims.action, 1));
    gw::learner::Policy policy(*learner.CurrentPolicy());
    const VectorF obs = VectorF::Random(dims.observation), goal = VectorF::Random(dims.goal_input);
    float sink = 0;
    for (int i = 0; i < 1000; ++i) sink += policy.Act(obs, goal)[0];
    int64_t acts = 0;
    auto t0 = Clock::now();
    while (Seconds(Clock::now() - t0) < seconds) {
      for (int i = 0; i < 1000; ++i) sink += policy.Act(obs, goal)[0];
      acts += 1000;
    }
    const double inference_us = 1e6 * Seconds(Clock::now() - t0) / acts;

    gw::learner::Mlp actor = learner.ddpg().actor();
    const gw::learner::MatrixF batch =
        gw::learner::MatrixF::Random(dims.observation + dims.goal_input, 256);
    actor.Forward(batch);
    int64_t forwards = 0;
    t0 = Clock::now();
    while (Seconds(Clock::now() - t0) < seconds / 2) {
      sink += actor.Forward(batch)(0, 0);
      ++forwards;
    }
    const double forward_us = 1e6 * Seconds(Clock::now() - t0) / forwards;

    std::printf(
        "{\"updates_per_s\": %.1f, \"updates_per_s_polyak_every_update\": %.1f, "
        "\"inference_us\": %.2f, \"forward_batch_us\": %.1f, \"batch\": %d, "
        "\"hidden\": [256, 256, 256], \"observation\": %d, \"goal\": %d, \"action\": %d, "
        "\"return_steps\": %d, \"checksum\": %.3g}\n",
        updates_per_s, updates_every, inference_us, forward_us, config.ddpg().batch_size(),
        dims.observation, dims.goal_input, dims.action, config.ddpg().return_steps(),
        static_cast<double>(sink));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "learner_bench: " << e.what() << "\n";
    return 1;
  }
}
