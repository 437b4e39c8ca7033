// Testbench episodes reach a running learner on their own topic (gw-testbench
// --stream-to-learner): gw-learner assembles them with the same checks as the actors'
// episodes, puts them into its replay and counts them apart; a bench chunk of another task is
// refused.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <optional>

#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"
#include "idl/config/task_fingerprint.h"
#include "idl/dds/participant.h"
#include "learner/learning/learner.h"
#include "learner/wire/episode_chunks.h"
#include "tests/support/child_process.h"
#include "tests/support/test_participant.h"

namespace {

namespace t = gw::testing;
using namespace std::chrono_literals;

gw::learner::Episode BenchEpisode(const gw::learner::EpisodeDims& d, int steps) {
  gw::learner::Episode e;
  e.observations = gw::learner::MatrixF::Random(d.observation, steps + 1) * 0.5f;
  e.achieved_goal_inputs = gw::learner::MatrixF::Random(d.goal_input, steps + 1) * 0.5f;
  e.achieved_goals = gw::learner::MatrixF::Random(d.goal, steps + 1) * 10.0f;
  e.actions = gw::learner::MatrixF::Random(d.action, steps) * 0.9f;
  e.goal_input = gw::learner::VectorF::Zero(d.goal_input);
  e.goal = gw::learner::VectorF::Zero(d.goal);
  e.outcome = gw::learner::EpisodeOutcome::kTimeout;
  e.policy_version = 0;  // the learner publishes version 0 when it starts
  return e;
}

TEST(BenchExperience, TheLearnerIngestsBenchEpisodesApartAndRefusesAnotherTask) {
  const std::string dir = t::MakeTempDir("bench_experience");
  gw::config::LearnerConfig config;
  gw::config::LoadConfigFile(
      std::string(std::getenv("GWNAV_SOURCE_DIR")) + "/deploy/config/learner.pbtxt", &config);
  std::ofstream(dir + "/learner.pbtxt") << gw::config::ConfigToText(config);
  t::ChildProcess learner(
      {t::Executable("gw-learner"), "--config", dir + "/learner.pbtxt", "--domain",
       std::to_string(t::TestDomain()), "--run-dir", dir + "/run", "--progress-period-s", "1"},
      dir + "/learner.log");
  gw::dds::Participant participant(t::TestParticipantOptions("bench_experience_test"));
  auto writer =
      participant.MakeWriterOnTopic<gw::rl::v2::EpisodeChunk>(gw::dds::kBenchEpisodeChunkTopic);
  auto weights = participant.MakeReader<gw::rl::v2::PolicyWeights>();
  ASSERT_TRUE(weights.WaitTakeNext(30s).has_value()) << learner.Output();  // it runs
  ASSERT_TRUE(writer.WaitForMatchedReaders(1, 20s));

  const gw::learner::EpisodeDims dims = gw::learner::TaskEpisodeDims(config.task());
  const uint64_t fingerprint = gw::config::TaskFingerprint(config.task());
  uint64_t seq = 0;
  for (int e = 0; e < 2; ++e) {
    for (const auto& chunk : gw::learner::SplitEpisode(BenchEpisode(dims, 40), dims, fingerprint, 0,
                                                       static_cast<uint64_t>(e), &seq, 60000))
      writer.Write(chunk);
  }
  EXPECT_TRUE(learner.WaitForOutput("bench episode 2 (timeout, 40 transitions", 20s))
      << learner.Output();
  // In the replay, and not among the actors' counts: no training episode, no env step.
  auto stats = participant.MakeReader<gw::rl::v2::TrainingStats>();
  std::optional<gw::rl::v2::TrainingStats> newest;
  for (int k = 0; k < 40 && !(newest && newest->replay_transitions() >= 80); ++k) {
    if (auto s = stats.WaitTakeNext(500ms)) newest = s;
  }
  ASSERT_TRUE(newest.has_value());
  EXPECT_EQ(newest->replay_transitions(), 80u);
  EXPECT_EQ(newest->episodes(), 0u);
  EXPECT_EQ(newest->env_steps(), 0u);
  // Another task's chunk is refused, as an actor's would be.
  uint64_t other_seq = 0;
  for (const auto& chunk : gw::learner::SplitEpisode(BenchEpisode(dims, 10), dims, fingerprint + 1,
                                                     1, 0, &other_seq, 60000))
    writer.Write(chunk);
  EXPECT_TRUE(learner.WaitForOutput("bench chunk refused", 20s)) << learner.Output();
  learner.Signal(SIGTERM);
  EXPECT_EQ(learner.WaitExit(60s), 0) << learner.Output();
}

}  // namespace
