// The topic table from discovery data: counts, owners, sorting, unknown owners, type conflicts.
#include "deploy/monitor/domain_graph.h"

#include <gtest/gtest.h>

#include <sstream>

namespace m = gw::monitor;
using gw::dds::DiscoveredEndpoint;
using gw::dds::DiscoveredParticipant;

namespace {

DiscoveredParticipant Peer(const std::string& name, const std::string& guid, int64_t pid) {
  DiscoveredParticipant p;
  p.name = name;
  p.guid_prefix = guid;
  p.host = "hostA";
  p.pid = pid;
  return p;
}

DiscoveredEndpoint Endpoint(const std::string& guid, const std::string& topic,
                            const std::string& type, bool writer) {
  DiscoveredEndpoint e;
  e.participant_guid_prefix = guid;
  e.topic_name = topic;
  e.type_name = type;
  e.writer = writer;
  return e;
}

}  // namespace

TEST(DomainGraph, IdentityComesFromTheNameAndDiscovery) {
  const m::ProcessIdentity actor = m::IdentityOf(Peer("actor_worker:12", "g", 77));
  EXPECT_EQ(actor.role, "actor_worker");
  EXPECT_EQ(actor.id, "12");
  EXPECT_EQ(m::Describe(actor), "actor_worker:12 (hostA, pid 77)");
  const m::ProcessIdentity learner = m::IdentityOf(Peer("learner", "g", 5));
  EXPECT_EQ(learner.role, "learner");
  EXPECT_EQ(learner.id, "");
  EXPECT_EQ(m::IdentityOf(Peer("", "g", 0)).role, "?");
}

TEST(DomainGraph, TopicsCountTheirWritersAndReadersAndNameTheirProcesses) {
  const std::vector<DiscoveredParticipant> peers = {
      Peer("learner", "L", 1), Peer("actor_worker:0", "A0", 2), Peer("actor_worker:1", "A1", 3)};
  const std::string chunk = "gw::rl::v2::EpisodeChunk";
  const std::vector<DiscoveredEndpoint> endpoints = {
      Endpoint("A1", "gw/rl/EpisodeChunk", chunk, true),
      Endpoint("A0", "gw/rl/EpisodeChunk", chunk, true),
      Endpoint("L", "gw/rl/EpisodeChunk", chunk, false),
      Endpoint("L", "gw/rl/ActorControl", "gw::rl::v2::ActorControl", true),
      Endpoint("X", "gw/rl/ActorControl", "gw::rl::v2::ActorControl", false)};
  const auto rows = m::TopicTable(peers, endpoints);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].topic, "gw/rl/ActorControl");  // sorted by name
  EXPECT_EQ(rows[0].readers, std::vector<std::string>{"? (guid X)"});
  EXPECT_EQ(rows[1].type, chunk);
  EXPECT_EQ(rows[1].writers, (std::vector<std::string>{"actor_worker:0 (hostA, pid 2)",
                                                       "actor_worker:1 (hostA, pid 3)"}));
  EXPECT_EQ(rows[1].readers, std::vector<std::string>{"learner (hostA, pid 1)"});
  EXPECT_FALSE(rows[1].type_conflict);
  std::ostringstream text;
  m::PrintTopicTable(rows, text);
  EXPECT_NE(text.str().find("gw/rl/EpisodeChunk  [gw::rl::v2::EpisodeChunk]  writers 2, readers 1"),
            std::string::npos)
      << text.str();
}

TEST(DomainGraph, ATopicWhoseEndpointsDisagreeOnTheTypeIsFlagged) {
  const auto rows =
      m::TopicTable({}, {Endpoint("A", "gw/rl/EvalResult", "gw::rl::v1::EvalResult", true),
                         Endpoint("B", "gw/rl/EvalResult", "gw::rl::v2::EvalResult", false)});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].type_conflict);
  std::ostringstream text;
  m::PrintTopicTable(rows, text);
  EXPECT_NE(text.str().find("TYPES DIFFER"), std::string::npos);
}
