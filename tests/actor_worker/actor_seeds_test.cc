// The seeds of an actor (actor_node.h): every actor of one config gets streams of its own, with
// the default seed 0 and with a seed set in the config, and two config seeds give two runs.
#include <gtest/gtest.h>

#include <cstdint>
#include <set>

#include "actor_worker/node/actor_node.h"

namespace {

using gw::actor::ActorExplorationSeed;
using gw::actor::ActorTaskSeed;

TEST(ActorSeeds, EveryActorOfOneConfigSeedHasItsOwn) {
  for (uint64_t config_seed : {0ull, 1ull, 2ull, 12345ull}) {
    std::set<uint64_t> exploration, task;
    for (uint32_t id = 0; id < 200; ++id) {
      exploration.insert(ActorExplorationSeed(config_seed, id));
      task.insert(ActorTaskSeed(config_seed, id));
    }
    EXPECT_EQ(exploration.size(), 200u) << "config seed " << config_seed;
    EXPECT_EQ(task.size(), 200u) << "config seed " << config_seed;
  }
}

TEST(ActorSeeds, AnotherConfigSeedIsAnotherRun) {
  for (uint32_t id = 0; id < 15; ++id) {
    EXPECT_NE(ActorExplorationSeed(1, id), ActorExplorationSeed(2, id)) << id;
    EXPECT_NE(ActorExplorationSeed(0, id), ActorExplorationSeed(2, id)) << id;
    EXPECT_NE(ActorTaskSeed(1, id), ActorTaskSeed(2, id)) << id;
  }
}

TEST(ActorSeeds, TheDefaultSeedKeepsTheStreamsOfEarlierRuns) {
  // Runs with `seed: 0` (the default) recorded before the seeds were mixed with the actor id
  // (docs/runs/, deploy/policies/) stay reproducible.
  for (uint32_t id : {0u, 1u, 14u}) {
    EXPECT_EQ(ActorExplorationSeed(0, id), 0x5851F42D4C957F2Dull * (id + 1ull)) << id;
    EXPECT_EQ(ActorTaskSeed(0, id), 7777ull * 1000003ull + id) << id;
  }
}

}  // namespace
