// PolicyWeights, the learner's largest sample: 1.2 MB arrives intact across processes, over
// UDP loopback and over shared memory, and a reader that joins late still gets the newest one
// and only that one (reliable, transient-local, keep-last 1).
#include <gtest/gtest.h>

#include <chrono>

#include "idl/dds/participant.h"
#include "idl/dds/policy_weights_crc.h"
#include "tests/support/child_process.h"
#include "tests/support/wire_samples.h"

namespace {

using namespace std::chrono_literals;
namespace t = gw::testing;
using gw::rl::v2::PolicyWeights;

constexpr size_t kFloats = 300000;  // 1.2 MB of parameters

gw::dds::ParticipantOptions Options(const std::string& profile) {
  gw::dds::ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(t::TestDomain());
  options.profile = profile;
  options.name = "weights_reader";
  return options;
}

void ExpectLateJoinerGetsLargeWeights(const std::string& profile) {
  const std::string dir = t::MakeTempDir("policy_weights");
  t::ChildProcess peer({t::ExecutableDir() + "/gw-wire-peer", "weights", "--domain",
                        std::to_string(t::TestDomain()), "--transport", profile, "--floats",
                        std::to_string(kFloats), "--version", "17", "--seconds", "60"},
                       dir + "/peer.txt");
  // Published before this process has any reader: what arrives below is the durable copy.
  ASSERT_TRUE(peer.WaitForOutput("published version 17", 20s)) << peer.Output();

  gw::dds::Participant participant(Options(profile));
  auto reader = participant.MakeReader<PolicyWeights>();
  const auto weights = reader.WaitTakeNext(15s);
  ASSERT_TRUE(weights.has_value()) << "late joiner got no PolicyWeights over " << profile;
  EXPECT_EQ(weights->version(), 17u);
  ASSERT_EQ(weights->parameters().size(), kFloats);
  EXPECT_EQ(gw::dds::PolicyWeightsCrc(*weights), weights->crc32());
  EXPECT_TRUE(*weights == t::MakePolicyWeights(17, kFloats));

  peer.Signal(SIGTERM);
  EXPECT_EQ(peer.WaitExit(10s), 0) << peer.Output();
}

TEST(PolicyWeights, LargeSampleReachesALateJoinerOverLoopbackUdp) {
  ExpectLateJoinerGetsLargeWeights("loopback");
}

TEST(PolicyWeights, LargeSampleReachesALateJoinerOverSharedMemory) {
  ExpectLateJoinerGetsLargeWeights("local");
}

TEST(PolicyWeights, LateJoinerGetsOnlyTheNewestVersion) {
  gw::dds::Participant learner(Options("loopback"));
  auto writer = learner.MakeWriter<PolicyWeights>();
  for (uint64_t version = 1; version <= 3; ++version) {
    ASSERT_TRUE(writer.Write(t::MakePolicyWeights(version, 1000)));
  }
  gw::dds::Participant actor(Options("loopback"));
  auto reader = actor.MakeReader<PolicyWeights>();
  const auto first = reader.WaitTakeNext(10s);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->version(), 3u);
  // Nothing older follows: keep-last 1 on the writer dropped versions 1 and 2.
  EXPECT_FALSE(reader.WaitTakeNext(500ms).has_value());
}

}  // namespace
