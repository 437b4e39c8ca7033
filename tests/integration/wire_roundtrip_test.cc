// Every wire type crosses a process boundary and comes back unchanged: this process writes a
// sample with every field set, gw-wire-peer republishes it on <topic>/echo, and the echo must
// equal the original field by field.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"
#include "tests/support/wire_samples.h"

namespace {

using namespace std::chrono_literals;
namespace t = gw::testing;

class WireRoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(t::MakeTempDir("wire_roundtrip"));
    peer_ = new t::ChildProcess({t::ExecutableDir() + "/gw-wire-peer", "echo", "--domain",
                                 std::to_string(t::TestDomain()), "--seconds", "100"},
                                *dir_ + "/peer.txt");
    ASSERT_TRUE(peer_->WaitForOutput("ready", 20s)) << peer_->Output();
    gw::dds::ParticipantOptions options;
    options.domain_id = static_cast<uint32_t>(t::TestDomain());
    options.name = "roundtrip";
    participant_ = new gw::dds::Participant(options);
  }
  static void TearDownTestSuite() {
    delete participant_;
    peer_->Signal(SIGTERM);
    EXPECT_EQ(peer_->WaitExit(10s), 0) << peer_->Output();
    delete peer_;
    delete dir_;
  }

  template <class T>
  void ExpectRoundTrip(const T& sample) {
    auto writer = participant_->MakeWriter<T>();
    auto reader = participant_->MakeReaderOnTopic<T>(
        std::string(gw::dds::TopicFor<T>().topic_name) + "/echo");
    ASSERT_TRUE(writer.WaitForMatchedReaders(1, 10s));
    ASSERT_TRUE(reader.WaitForMatchedWriters(1, 10s));
    // Best-effort topics may lose a sample while the peer's endpoints settle: resend until
    // the echo arrives, at most for 10 s.
    std::optional<T> echo;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (!echo && std::chrono::steady_clock::now() < deadline) {
      ASSERT_TRUE(writer.Write(sample));
      echo = reader.WaitTakeNext(300ms);
    }
    ASSERT_TRUE(echo.has_value()) << "no echo for " << gw::dds::TopicFor<T>().topic_name;
    EXPECT_TRUE(*echo == sample) << gw::dds::TopicFor<T>().topic_name << " changed in transit";
  }

  static std::string* dir_;
  static t::ChildProcess* peer_;
  static gw::dds::Participant* participant_;
};

std::string* WireRoundTrip::dir_ = nullptr;
t::ChildProcess* WireRoundTrip::peer_ = nullptr;
gw::dds::Participant* WireRoundTrip::participant_ = nullptr;

TEST_F(WireRoundTrip, EpisodeChunk) { ExpectRoundTrip(t::MakeEpisodeChunk(1, 300)); }
TEST_F(WireRoundTrip, PolicyWeights) { ExpectRoundTrip(t::MakePolicyWeights(2, 5000)); }
TEST_F(WireRoundTrip, ActorStatus) { ExpectRoundTrip(t::MakeActorStatus(3, 7)); }
TEST_F(WireRoundTrip, ActorControl) { ExpectRoundTrip(t::MakeActorControl(4)); }
TEST_F(WireRoundTrip, EvalResult) { ExpectRoundTrip(t::MakeEvalResult(5)); }
TEST_F(WireRoundTrip, TrainingStats) { ExpectRoundTrip(t::MakeTrainingStats(6)); }
TEST_F(WireRoundTrip, IngestGate) { ExpectRoundTrip(t::MakeIngestGate(11)); }
TEST_F(WireRoundTrip, FluoroFrame) { ExpectRoundTrip(t::MakeFluoroFrame(7)); }
TEST_F(WireRoundTrip, TrackingPoints) { ExpectRoundTrip(t::MakeTrackingPoints(8)); }
TEST_F(WireRoundTrip, ManipulatorCommand) { ExpectRoundTrip(t::MakeManipulatorCommand(9)); }
TEST_F(WireRoundTrip, ManipulatorState) { ExpectRoundTrip(t::MakeManipulatorState(10)); }

}  // namespace
