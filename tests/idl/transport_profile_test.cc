// The transport profiles say what docs/architecture.md (section 5) promises: "loopback" sends on
// 127.0.0.1 only and never multicasts; "local" adds shared memory; wrong names fail loudly. The
// announced locators of a discovered peer are checked too, since that is what other participants
// use.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"

namespace {

using namespace std::chrono_literals;
using gw::dds::Participant;
using gw::dds::ParticipantOptions;

ParticipantOptions Options(const std::string& profile, const std::string& name) {
  ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(gw::testing::TestDomain());
  options.profile = profile;
  options.name = name;
  return options;
}

bool OnLoopback(const std::string& locator) {
  return locator.find("[127.0.0.1]") != std::string::npos;
}

TEST(TransportProfile, LoopbackUsesOnlyUdpOnLocalhostAndNoMulticast) {
  Participant participant(Options("loopback", "probe"));
  const auto t = participant.Transport();
  EXPECT_FALSE(t.builtin_transports);
  ASSERT_EQ(t.transports.size(), 1u);
  EXPECT_EQ(t.transports[0], "UDPv4 interfaces=[127.0.0.1]");
  EXPECT_TRUE(t.metatraffic_multicast.empty());
  EXPECT_TRUE(t.default_multicast.empty());
  ASSERT_FALSE(t.metatraffic_unicast.empty());
  ASSERT_FALSE(t.initial_peers.empty());
  for (const auto& l : t.metatraffic_unicast) EXPECT_TRUE(OnLoopback(l)) << l;
  for (const auto& l : t.default_unicast) EXPECT_TRUE(OnLoopback(l)) << l;
  for (const auto& l : t.initial_peers) EXPECT_TRUE(OnLoopback(l)) << l;
}

TEST(TransportProfile, LocalAddsSharedMemoryBesideLoopbackUdp) {
  Participant participant(Options("local", "probe"));
  const auto t = participant.Transport();
  EXPECT_FALSE(t.builtin_transports);
  EXPECT_NE(std::find(t.transports.begin(), t.transports.end(), "SHM segment=33554432"),
            t.transports.end());
  EXPECT_NE(std::find(t.transports.begin(), t.transports.end(), "UDPv4 interfaces=[127.0.0.1]"),
            t.transports.end());
  EXPECT_TRUE(t.metatraffic_multicast.empty());
}

TEST(TransportProfile, DiscoveredPeersAnnounceOnlyLoopbackUnicastLocators) {
  Participant a(Options("loopback", "a"));
  Participant b(Options("loopback", "b"));
  ASSERT_TRUE(a.WaitForDiscovered(1, 10s));
  ASSERT_TRUE(b.WaitForDiscovered(1, 10s));
  const auto peers = a.DiscoveredParticipants();
  ASSERT_EQ(peers.size(), 1u);
  EXPECT_EQ(peers[0].name, "b");
  EXPECT_TRUE(peers[0].multicast_locators.empty());
  ASSERT_FALSE(peers[0].unicast_locators.empty());
  for (const auto& l : peers[0].unicast_locators) EXPECT_TRUE(OnLoopback(l)) << l;
}

TEST(TransportProfile, UnknownProfileNamesTheProfileAndFile) {
  try {
    Participant participant(Options("lopback", "x"));
    FAIL() << "no error";
  } catch (const gw::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown DDS transport profile 'lopback'"),
              std::string::npos)
        << e.what();
  }
}

TEST(TransportProfile, DomainAbove232IsRefused) {
  ParticipantOptions options = Options("loopback", "x");
  options.domain_id = 233;
  EXPECT_THROW(Participant{options}, gw::dds::DdsError);
}

TEST(TransportProfile, UnknownEndpointProfileIsRefused) {
  Participant participant(Options("loopback", "x"));
  EXPECT_THROW(participant.MakeWriter<gw::rl::v2::TrainingStats>("no_such_writer"),
               gw::dds::DdsError);
}

}  // namespace

// ---- multihost: this host's address from the peer list, nothing else ------------------------

// 192.0.2.0/24 is TEST-NET-1 (RFC 5737): no machine has it, so it stands for another host.
constexpr const char* kOtherHost = "192.0.2.7";

TEST(TransportProfile, MultihostBindsAndAnnouncesOnlyThisHostsAddressAndAsksEveryPeer) {
  auto options = Options("multihost", "probe");
  options.peer_addresses = {kOtherHost, "127.0.0.1"};  // this machine is the one with 127.0.0.1
  Participant participant(options);
  const auto t = participant.Transport();
  EXPECT_FALSE(t.builtin_transports);
  ASSERT_EQ(t.transports.size(), 1u);
  EXPECT_EQ(t.transports[0], "UDPv4 interfaces=[127.0.0.1]");
  EXPECT_TRUE(t.metatraffic_multicast.empty());
  EXPECT_TRUE(t.default_multicast.empty());
  ASSERT_EQ(t.metatraffic_unicast.size(), 1u);
  EXPECT_TRUE(OnLoopback(t.metatraffic_unicast[0])) << t.metatraffic_unicast[0];
  for (const auto& l : t.default_unicast) EXPECT_TRUE(OnLoopback(l)) << l;
  const auto asks = [&](const std::string& address) {
    return std::any_of(t.initial_peers.begin(), t.initial_peers.end(), [&](const auto& l) {
      return l.find("[" + address + "]") != std::string::npos;
    });
  };
  EXPECT_TRUE(asks(kOtherHost));
  EXPECT_TRUE(asks("127.0.0.1"));
}

TEST(TransportProfile, MultihostParticipantsOnOneHostFindEachOtherAndNameTheirAddress) {
  auto a_options = Options("multihost", "a");
  a_options.peer_addresses = {"127.0.0.1", kOtherHost};
  auto b_options = a_options;
  b_options.name = "b";
  Participant a(a_options);
  Participant b(b_options);
  ASSERT_TRUE(a.WaitForDiscovered(1, 10s));
  const auto peers = a.DiscoveredParticipants();
  ASSERT_EQ(peers.size(), 1u);
  EXPECT_NE(peers[0].host.find("@127.0.0.1"), std::string::npos) << peers[0].host;
  EXPECT_TRUE(peers[0].multicast_locators.empty());
}

void ExpectRefused(const ParticipantOptions& options, const std::string& fragment) {
  try {
    Participant participant(options);
    FAIL() << "no error, expected one with: " << fragment;
  } catch (const gw::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(TransportProfile, MultihostRefusesMissingPeersAPeerListWithoutThisHostAndBadAddresses) {
  ::unsetenv("GWNAV_DDS_PEERS");
  ::unsetenv("GWNAV_DDS_ADDRESS");
  auto options = Options("multihost", "x");
  ExpectRefused(options, "needs the cluster's peer addresses");
  options.peer_addresses = {kOtherHost};
  ExpectRefused(options, "is an address of this machine");
  options.peer_addresses = {"127.0.0.1", "10.0.0.300"};
  ExpectRefused(options, "'10.0.0.300' is not a dotted IPv4 address");
  options.peer_addresses = {"127.0.0.1", "239.255.0.1"};
  ExpectRefused(options, "'239.255.0.1' is not a unicast address");
  options.peer_addresses = {"127.0.0.1"};
  options.host_address = kOtherHost;
  ExpectRefused(options, "192.0.2.7 is not an address of this machine");
}

TEST(TransportProfile, MultihostTakesPeersFromTheEnvironmentWhenNoneAreGiven) {
  ::setenv("GWNAV_DDS_PEERS", "192.0.2.7, 127.0.0.1", 1);
  Participant participant(Options("multihost", "env"));
  ::unsetenv("GWNAV_DDS_PEERS");
  EXPECT_EQ(participant.Transport().transports.at(0), "UDPv4 interfaces=[127.0.0.1]");
}

TEST(TransportProfile, LoopbackRefusesPeerAddressesSoNothingLeavesTheHostByAccident) {
  auto options = Options("loopback", "x");
  options.peer_addresses = {"127.0.0.1", kOtherHost};
  ExpectRefused(options, "is not a multi-host profile");
}
