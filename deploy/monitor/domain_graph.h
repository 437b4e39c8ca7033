// What `gw-monitor list` shows: every topic on the domain with its type, how many writers and
// readers it has and which processes they belong to, from DDS discovery alone (no sample is
// read, so listing costs the writers nothing).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "idl/dds/participant.h"

namespace gw::monitor {

// The process behind a participant: its role and id from the participant's name ("actor_worker:3"
// is role actor_worker, id 3; "learner" is role learner, no id), host and pid from discovery.
struct ProcessIdentity {
  std::string role, id, host;
  int64_t pid = 0;
};
ProcessIdentity IdentityOf(const gw::dds::DiscoveredParticipant& participant);
// "actor_worker:3 (host, pid 1234)", or "? (guid ...)" for an endpoint whose owner is not known.
std::string Describe(const ProcessIdentity& identity);

struct TopicRow {
  std::string topic, type;
  std::vector<std::string> writers, readers;  // Describe() of each endpoint's process
  bool type_conflict = false;                 // endpoints disagree on the type
};

// One row per topic name, sorted by name; endpoints of participants not (or no longer) known
// still count, as "? (guid ...)".
std::vector<TopicRow> TopicTable(const std::vector<gw::dds::DiscoveredParticipant>& participants,
                                 const std::vector<gw::dds::DiscoveredEndpoint>& endpoints);

// The table as `list` prints it: a line per topic, then its writers and readers indented.
void PrintTopicTable(const std::vector<TopicRow>& rows, std::ostream& out);

}  // namespace gw::monitor
