// Keyed ActorStatus: thirty actor instances from one writer all reach a late-joining reader
// (Fast DDS keeps 10 instances unless the profile raises max_instances), and a writer killed
// with SIGKILL is seen as not alive once its manual-liveliness lease (3 s) runs out.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <map>
#include <thread>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"
#include "tests/support/wire_samples.h"

namespace {

using namespace std::chrono_literals;
namespace t = gw::testing;
using gw::rl::v2::ActorStatus;

template <class Pred>
bool Eventually(std::chrono::milliseconds timeout, Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

TEST(ActorStatus, ThirtyInstancesReachALateJoinerAndAKilledWriterLosesLiveliness) {
  constexpr uint32_t kActors = 30;
  const std::string dir = t::MakeTempDir("actor_status");
  t::ChildProcess peer({t::ExecutableDir() + "/gw-wire-peer", "status", "--domain",
                        std::to_string(t::TestDomain()), "--instances", std::to_string(kActors),
                        "--seconds", "60"},
                       dir + "/peer.txt");
  ASSERT_TRUE(peer.WaitForOutput("published 30", 20s)) << peer.Output();

  gw::dds::ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(t::TestDomain());
  options.name = "monitor";
  gw::dds::Participant participant(options);
  auto reader = participant.MakeReader<ActorStatus>();
  std::map<uint32_t, ActorStatus> by_actor;
  ASSERT_TRUE(Eventually(15s, [&] {
    while (auto status = reader.TakeNext()) by_actor[status->actor_id()] = *status;
    return by_actor.size() == kActors;
  })) << "got " << by_actor.size() << " of " << kActors << " instances";
  for (const auto& [id, status] : by_actor) {
    EXPECT_TRUE(status == t::MakeActorStatus(id, id)) << "actor " << id;
  }

  ASSERT_TRUE(Eventually(10s, [&] { return reader.Liveliness().alive_writers == 1; }));
  const auto killed_at = std::chrono::steady_clock::now();
  peer.Signal(SIGKILL);
  ASSERT_TRUE(peer.WaitExit(5s).has_value());
  EXPECT_TRUE(Eventually(8s, [&] { return reader.Liveliness().alive_writers == 0; }))
      << "the killed writer still counts as alive";
  EXPECT_GE(reader.Liveliness().lost_events, 1u);
  const auto noticed_after = std::chrono::steady_clock::now() - killed_at;
  // The lease is 3 s: noticing much earlier would mean liveliness is not what was measured.
  EXPECT_GE(noticed_after, 1s);
}

}  // namespace
