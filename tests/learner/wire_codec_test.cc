// Episodes and policies on the wire: SplitEpisode -> EpisodeAssembler gives back the episode
// bit for bit within the chunk size budget; every malformed or out-of-sequence chunk is refused
// and counted and never yields half an episode; PolicyWeights round-trips a snapshot and refuses
// a damaged one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gw_rlPubSubTypes.h"
#include "learner/wire/episode_chunks.h"
#include "learner/wire/policy_weights.h"

namespace gw::learner {
namespace {

namespace wire = gw::rl::v2;

const EpisodeDims kDims{37, 2, 3, 2};

// The task fingerprint both sides of these tests run (any value: they only compare it).
constexpr uint64_t kTask = 0x5eed7a5cf00d0001ull;

Episode MakeEpisode(int steps, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  auto fill = [&](MatrixF* m, int rows, int cols) {
    m->resize(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) (*m)(i, j) = u(rng);
  };
  Episode e;
  fill(&e.observations, kDims.observation, steps + 1);
  fill(&e.achieved_goal_inputs, kDims.goal_input, steps + 1);
  fill(&e.achieved_goals, kDims.goal, steps + 1);
  fill(&e.actions, kDims.action, steps);
  e.goal_input = VectorF::Constant(kDims.goal_input, 0.25f);
  e.goal = VectorF::Constant(kDims.goal, 40.0f);
  e.outcome = EpisodeOutcome::kEntanglement;
  e.policy_version = 7;
  return e;
}

size_t SerializedBytes(const wire::EpisodeChunk& c) {
  wire::EpisodeChunkPubSubType type;
  return type.getSerializedSizeProvider(const_cast<wire::EpisodeChunk*>(&c))();
}

TEST(EpisodeChunks, SplitAndReassembleIsExactAndWithinBudget) {
  const Episode e = MakeEpisode(300, 1);
  uint64_t seq = 5;
  const auto chunks = SplitEpisode(e, kDims, kTask, 3, 11, &seq, 12000);
  ASSERT_GT(chunks.size(), 3u);
  EXPECT_EQ(seq, 5 + chunks.size());
  for (const auto& c : chunks) EXPECT_LE(SerializedBytes(c), 12000u);
  EpisodeAssembler assembler(kDims, 300, kTask);
  std::optional<Episode> out;
  for (size_t i = 0; i < chunks.size(); ++i) {
    auto r = assembler.Add(chunks[i], 7);
    EXPECT_EQ(r.error, "");
    EXPECT_EQ(r.episode.has_value(), i + 1 == chunks.size());
    if (r.episode) out = std::move(r.episode);
  }
  ASSERT_TRUE(out);
  EXPECT_EQ(out->observations, e.observations);
  EXPECT_EQ(out->achieved_goal_inputs, e.achieved_goal_inputs);
  EXPECT_EQ(out->achieved_goals, e.achieved_goals);
  EXPECT_EQ(out->actions, e.actions);
  EXPECT_EQ(out->goal_input, e.goal_input);
  EXPECT_EQ(out->goal, e.goal);
  EXPECT_EQ(out->outcome, e.outcome);
  EXPECT_EQ(out->policy_version, 7);
  EXPECT_EQ(assembler.counters().episodes_completed, 1);
  EXPECT_EQ(assembler.counters().chunks_rejected, 0);
}

TEST(EpisodeChunks, DefaultBudgetFitsAWholeLiverEpisodeInOneDatagram) {
  uint64_t seq = 0;
  const auto chunks = SplitEpisode(MakeEpisode(300, 2), kDims, kTask, 0, 0, &seq, 60000);
  EXPECT_EQ(chunks.size(), 1u);
  EXPECT_LE(SerializedBytes(chunks[0]), 60000u);
}

class AssemblerRefuses : public ::testing::Test {
 protected:
  void SetUp() override {
    uint64_t seq = 0;
    chunks_ = SplitEpisode(MakeEpisode(100, 3), kDims, kTask, 1, 0, &seq, 6000);
    ASSERT_GE(chunks_.size(), 3u);
  }
  std::vector<wire::EpisodeChunk> chunks_;
  EpisodeAssembler assembler_{kDims, 300, kTask};
};

TEST_F(AssemblerRefuses, AGapDropsTheEpisodeAndNothingOfItIsInserted) {
  EXPECT_EQ(assembler_.Add(chunks_[0], 7).error, "");
  auto r = assembler_.Add(chunks_[2], 7);  // chunk 1 lost
  EXPECT_NE(r.error.find("chunks lost"), std::string::npos) << r.error;
  for (size_t i = 3; i < chunks_.size(); ++i) EXPECT_FALSE(assembler_.Add(chunks_[i], 7).episode);
  EXPECT_EQ(assembler_.counters().episodes_completed, 0);
  EXPECT_EQ(assembler_.counters().episodes_dropped, 1);
  // The actor's next episode goes through.
  uint64_t seq = chunks_.back().chunk_seq() + 1;
  const auto next = SplitEpisode(MakeEpisode(20, 4), kDims, kTask, 1, 1, &seq, 60000);
  EXPECT_TRUE(assembler_.Add(next[0], 7).episode);
}

TEST_F(AssemblerRefuses, ARestartedActorsUnfinishedEpisodeIsDropped) {
  assembler_.Add(chunks_[0], 7);
  uint64_t seq = 0;  // a new process numbers from 0
  const auto fresh = SplitEpisode(MakeEpisode(20, 5), kDims, kTask, 1, 0, &seq, 60000);
  const auto r = assembler_.Add(fresh[0], 7);
  EXPECT_TRUE(r.episode);
  EXPECT_NE(r.dropped.find("restarted"), std::string::npos);
  EXPECT_EQ(assembler_.counters().episodes_dropped, 1);
}

TEST_F(AssemblerRefuses, ALostActorsEpisodeIsDiscarded) {
  assembler_.Add(chunks_[0], 7);
  EXPECT_EQ(assembler_.unfinished_episodes(), 1);
  EXPECT_TRUE(assembler_.DropActor(1));
  EXPECT_EQ(assembler_.unfinished_episodes(), 0);
  // Its later chunks are the middle of an episode this learner never saw begin: skipped.
  EXPECT_FALSE(assembler_.Add(chunks_[1], 7).episode);
  EXPECT_EQ(assembler_.counters().chunks_skipped, 1);
}

TEST_F(AssemblerRefuses, MalformedChunks) {
  auto refused = [&](wire::EpisodeChunk c, const std::string& why) {
    EpisodeAssembler a(kDims, 300, kTask);
    const auto r = a.Add(c, 7);
    EXPECT_FALSE(r.episode);
    EXPECT_NE(r.error.find(why), std::string::npos) << r.error << " / wanted: " << why;
    EXPECT_EQ(a.counters().chunks_rejected, 1);
    return a.counters();
  };
  uint64_t seq = 0;
  const wire::EpisodeChunk good =
      SplitEpisode(MakeEpisode(10, 6), kDims, kTask, 2, 0, &seq, 60000)[0];
  wire::EpisodeChunk c = good;
  c.observation_dim(34);
  refused(c, "dimensions");
  c = good;
  c.observation().pop_back();
  refused(c, "observation holds");
  c = good;
  c.achieved_goal()[4] = std::nanf("");
  refused(c, "non-finite");
  c = good;
  c.action()[0] = 1.5f;
  refused(c, "outside [-1, 1]");
  c = good;
  c.policy_version(8);
  refused(c, "never published");
  c = good;
  c.outcome(wire::OUTCOME_NONE);
  refused(c, "outcome");
  c = good;
  c.outcome(wire::OUTCOME_SIM_ERROR);
  refused(c, "simulator failed");
  c = good;
  c.final_observation().clear();
  refused(c, "final_observation");
  c = good;
  c.first_step(295);
  refused(c, "exceed the episode limit");
  c = good;
  c.num_steps(0);
  refused(c, "without steps");
  c = good;
  c.task_fingerprint(kTask ^ 1);
  EXPECT_EQ(refused(c, "task fingerprint 5eed7a5cf00d0000 is not the learner's 5eed7a5cf00d0001")
                .chunks_of_another_task,
            1);
}

// A whole episode of another task, well formed in every other respect, never gets in.
TEST(EpisodeChunks, AnEpisodeOfAnotherTaskIsRefusedWhole) {
  uint64_t seq = 0;
  const auto chunks = SplitEpisode(MakeEpisode(300, 9), kDims, kTask + 1, 4, 0, &seq, 12000);
  EpisodeAssembler assembler(kDims, 300, kTask);
  for (const auto& c : chunks) {
    const auto r = assembler.Add(c, 7);
    EXPECT_FALSE(r.episode);
    EXPECT_NE(r.error.find("another task config"), std::string::npos) << r.error;
  }
  EXPECT_EQ(assembler.counters().chunks_of_another_task, static_cast<int64_t>(chunks.size()));
  EXPECT_EQ(assembler.counters().episodes_completed, 0);
}

PolicySnapshot MakeSnapshot() {
  PolicySnapshot s;
  s.version = 12;
  s.learner_updates = 600;
  s.actor_shape = {
      kDims.observation + kDims.goal_input, {16, 8}, kDims.action, OutputActivation::kTanh};
  std::mt19937_64 rng(9);
  Mlp actor(s.actor_shape, &rng);
  s.actor_parameters = actor.parameters();
  s.observation_mean = VectorF::LinSpaced(kDims.observation, -1, 1);
  s.observation_std = VectorF::Constant(kDims.observation, 0.5f);
  s.goal_mean = VectorF::Zero(kDims.goal_input);
  s.goal_std = VectorF::Ones(kDims.goal_input);
  s.clip = 5;
  s.action_low = VectorF(2);
  s.action_low << -6.28f, -10.0f;
  s.action_high = -s.action_low;
  return s;
}

TEST(PolicyWeightsCodec, RoundTripActsTheSame) {
  const PolicySnapshot s = MakeSnapshot();
  const wire::PolicyWeights w = ToPolicyWeights(s);
  EXPECT_EQ(w.layout_id(), "gwnav-mlp-tanh:39-16-8-2");
  EXPECT_EQ(w.layout().size(), 6u);
  PolicySnapshot back;
  ASSERT_EQ(FromPolicyWeights(w, &back), "");
  EXPECT_EQ(back.version, 12);
  EXPECT_EQ(back.actor_parameters, s.actor_parameters);
  Policy a(s), b(back);
  const VectorF obs = VectorF::LinSpaced(kDims.observation, -2, 3);
  const VectorF goal = VectorF::Constant(kDims.goal_input, 0.3f);
  EXPECT_EQ(a.Act(obs, goal), b.Act(obs, goal));
}

TEST(PolicyWeightsCodec, DamagedSamplesAreRefused) {
  const wire::PolicyWeights good = ToPolicyWeights(MakeSnapshot());
  PolicySnapshot out;
  out.version = -1;
  wire::PolicyWeights w = good;
  w.parameters()[10] += 1e-3f;
  EXPECT_NE(FromPolicyWeights(w, &out).find("CRC"), std::string::npos);
  w = good;
  w.layout_id("mlp-3x256-tanh");
  EXPECT_NE(FromPolicyWeights(w, &out).find("layout id"), std::string::npos);
  w = good;
  w.layout()[1].offset(3);
  EXPECT_NE(FromPolicyWeights(w, &out).find("does not match"), std::string::npos);
  w = good;
  w.observation_normalizer().stddev()[0] = 0;
  EXPECT_NE(FromPolicyWeights(w, &out).find("std"), std::string::npos);
  EXPECT_EQ(out.version, -1);  // never half written
}

}  // namespace
}  // namespace gw::learner
