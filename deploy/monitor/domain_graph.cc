#include "deploy/monitor/domain_graph.h"

#include <algorithm>
#include <map>
#include <ostream>

namespace gw::monitor {

ProcessIdentity IdentityOf(const gw::dds::DiscoveredParticipant& participant) {
  ProcessIdentity identity;
  const size_t colon = participant.name.rfind(':');
  if (colon == std::string::npos) {
    identity.role = participant.name;
  } else {
    identity.role.assign(participant.name, 0, colon);
    identity.id.assign(participant.name, colon + 1);
  }
  if (identity.role.empty()) identity.role.assign(1, '?');  // (not = "?": GCC 12 -Wrestrict)
  identity.host = participant.host;
  identity.pid = participant.pid;
  return identity;
}

std::string Describe(const ProcessIdentity& identity) {
  std::string text = identity.role + (identity.id.empty() ? "" : ":" + identity.id);
  if (!identity.host.empty() || identity.pid > 0) {
    text += " (" + (identity.host.empty() ? std::string("?") : identity.host) + ", pid " +
            std::to_string(identity.pid) + ")";
  }
  return text;
}

std::vector<TopicRow> TopicTable(const std::vector<gw::dds::DiscoveredParticipant>& participants,
                                 const std::vector<gw::dds::DiscoveredEndpoint>& endpoints) {
  std::map<std::string, std::string> owner;  // guid prefix -> Describe()
  for (const auto& participant : participants) {
    owner[participant.guid_prefix] = Describe(IdentityOf(participant));
  }
  std::map<std::string, TopicRow> rows;
  for (const auto& endpoint : endpoints) {
    TopicRow& row = rows[endpoint.topic_name];
    if (row.topic.empty()) {
      row.topic = endpoint.topic_name;
      row.type = endpoint.type_name;
    } else if (row.type != endpoint.type_name) {
      row.type_conflict = true;
    }
    const auto it = owner.find(endpoint.participant_guid_prefix);
    const std::string process =
        it != owner.end() ? it->second : "? (guid " + endpoint.participant_guid_prefix + ")";
    (endpoint.writer ? row.writers : row.readers).push_back(process);
  }
  std::vector<TopicRow> out;
  for (auto& [name, row] : rows) {
    std::sort(row.writers.begin(), row.writers.end());
    std::sort(row.readers.begin(), row.readers.end());
    out.push_back(std::move(row));
  }
  return out;
}

void PrintTopicTable(const std::vector<TopicRow>& rows, std::ostream& out) {
  if (rows.empty()) {
    out << "no topics: nothing else on this domain has a writer or a reader\n";
    return;
  }
  for (const TopicRow& row : rows) {
    out << row.topic << "  [" << row.type << (row.type_conflict ? ", TYPES DIFFER" : "")
        << "]  writers " << row.writers.size() << ", readers " << row.readers.size() << "\n";
    for (const auto& writer : row.writers) out << "    writer  " << writer << "\n";
    for (const auto& reader : row.readers) out << "    reader  " << reader << "\n";
  }
}

}  // namespace gw::monitor
