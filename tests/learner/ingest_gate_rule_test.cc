// IngestGateRule: the learner's intake closes at 2 m waiting episodes and opens again at m
// (m = max(live actors, 8)), with nothing in between changing it; chunks are taken up to 4 m.
#include "learner/node/ingest_gate_rule.h"

#include <gtest/gtest.h>

namespace {

using gw::learner::IngestGateRule;

TEST(IngestGateRule, ClosesAtTwiceTheActorsAndOpensAtTheActors) {
  IngestGateRule gate;
  const size_t actors = 15;
  EXPECT_TRUE(gate.open());
  for (size_t waiting = 0; waiting < 30; ++waiting) {
    EXPECT_FALSE(gate.Update(waiting, actors)) << waiting;
    EXPECT_TRUE(gate.open()) << waiting;
  }
  EXPECT_TRUE(gate.Update(30, actors));
  EXPECT_FALSE(gate.open());
  // Episodes still arriving, then being used up: closed until 15 are left.
  for (size_t waiting : {40, 45, 31, 30, 20, 16}) {
    EXPECT_FALSE(gate.Update(waiting, actors)) << waiting;
    EXPECT_FALSE(gate.open()) << waiting;
  }
  EXPECT_TRUE(gate.Update(15, actors));
  EXPECT_TRUE(gate.open());
  EXPECT_FALSE(gate.Update(16, actors));
  EXPECT_TRUE(gate.open());
}

TEST(IngestGateRule, AFewActorsKeepTheThresholdsOfEight) {
  for (size_t actors : {0, 1, 3, 8}) {
    EXPECT_EQ(IngestGateRule::OpenAt(actors), 8u) << actors;
    EXPECT_EQ(IngestGateRule::CloseAt(actors), 16u) << actors;
    EXPECT_EQ(IngestGateRule::TakeLimit(actors), 32u) << actors;
  }
  EXPECT_EQ(IngestGateRule::CloseAt(100), 200u);
  EXPECT_EQ(IngestGateRule::TakeLimit(100), 400u);
  IngestGateRule gate;
  EXPECT_FALSE(gate.Update(15, 3));
  EXPECT_TRUE(gate.Update(16, 3));
  EXPECT_FALSE(gate.Update(9, 3));
  EXPECT_TRUE(gate.Update(8, 3));
}

TEST(IngestGateRule, TheTakeLimitLeavesRoomForOneEpisodePerActorAfterClosing) {
  // Closing stops new episodes, not the ones under way: up to one more per live actor arrives.
  for (size_t actors : {1, 8, 15, 64}) {
    EXPECT_GE(IngestGateRule::TakeLimit(actors), IngestGateRule::CloseAt(actors) + actors)
        << actors;
  }
}

}  // namespace
