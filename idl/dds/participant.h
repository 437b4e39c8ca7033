// A DDS domain participant built from a named transport profile of idl/wire/qos_profiles.xml.
//
// Contract:
//  - The profiles file is loaded once per process before the first participant. Fast DDS's
//    implicit default file in the working directory is skipped (SKIP_DEFAULT_XML_FILE), so a
//    stray DEFAULT_FASTRTPS_PROFILES.xml cannot change the transport behind our back.
//  - The default profile is "loopback": nothing leaves 127.0.0.1 unless a caller names another
//    profile explicitly.
//  - Writers and readers made here keep the participant's internals alive (shared ownership),
//    so endpoints may outlive the Participant object; the DDS entities are deleted in the
//    right order regardless. Listeners are detached before their entity is deleted, and no
//    lock of ours is held while Fast DDS deletes an entity (2.9.1 deadlocks otherwise).
//  - A profile whose XML sets the DDS Security plugins (e.g. "secure") needs a PKI folder and a
//    role (participant_security.h): the participant presents that role's certificate and
//    permissions. A PKI folder given to a profile without security is an error, not ignored:
//    whoever set it meant the participant to be secure.
//  - Errors (bad domain, unknown profile, missing profiles file, missing or refused credentials)
//    throw DdsError naming the profile, file or value.
// Thread-safety: all methods may be called from any thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gw_rl.h"  // the wire types, so users of the layer need one include
#include "gw_tb.h"
#include "idl/dds/reader.h"
#include "idl/dds/topics.h"
#include "idl/dds/writer.h"

namespace gw::config {
class DdsConfig;
}

namespace gw::dds {

namespace detail {
struct ParticipantCore;
}

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Highest DDS domain id Fast DDS 2.9 accepts with the default port mapping.
inline constexpr uint32_t kMaxDomainId = 232;

struct ParticipantOptions {
  uint32_t domain_id = 0;
  std::string profile = "loopback";  // <participant profile_name=...> in the profiles file
  std::string name;                  // shown to other participants, e.g. "actor_worker:3"
  std::string profiles_file;         // empty: ResolveProfilesFile()
  // DDS Security, used only by a secure profile: the PKI folder (deploy/pki.sh) and the role
  // whose credentials this participant presents (one of kSecurityRoles).
  std::string security_dir;
  std::string role;
  // Multi-host profiles only (participant_addresses.h): every host of the cluster, and this
  // host's address among them (empty: found from this machine's interfaces). Empty peers fall
  // back to $GWNAV_DDS_PEERS and $GWNAV_DDS_ADDRESS.
  std::vector<std::string> peer_addresses;
  std::string host_address;
};

// The options of a process's participant from its config's dds block (domain, transport
// profile, profiles file, PKI folder), the role it has under DDS Security, and the name it shows
// to the others (empty: the role).
ParticipantOptions ParticipantOptionsFor(const gw::config::DdsConfig& dds, std::string role,
                                         std::string name = {});

// The profiles file to load: $GWNAV_QOS_PROFILES if set, else share/gwnav/qos_profiles.xml
// next to the running executable's bin/ folder, else the copy in the source tree.
std::string ResolveProfilesFile();

// What a participant is configured to send on and listen to, for checks and for operators.
struct TransportSummary {
  bool builtin_transports = false;
  std::vector<std::string> transports;  // "UDPv4 interfaces=[127.0.0.1]", "SHM segment=33554432"
  std::vector<std::string> metatraffic_unicast;
  std::vector<std::string> metatraffic_multicast;
  std::vector<std::string> default_unicast;
  std::vector<std::string> default_multicast;
  std::vector<std::string> initial_peers;
};

// Another participant seen through discovery, with the locators it announced and the process
// behind it: every gwnav participant announces its host name and pid (discovery properties
// "gwnav.host" and "gwnav.pid"); a foreign one has an empty host and pid 0.
struct DiscoveredParticipant {
  std::string name;
  std::string guid_prefix;
  std::vector<std::string> unicast_locators;    // "UDPv4:[127.0.0.1]:7411", metatraffic + user
  std::vector<std::string> multicast_locators;  // must stay empty under loopback profiles
  std::string host;
  int64_t pid = 0;
};

// A writer or reader of another participant, seen through endpoint discovery.
struct DiscoveredEndpoint {
  std::string participant_guid_prefix;  // DiscoveredParticipant::guid_prefix of its owner
  std::string topic_name;
  std::string type_name;  // the versioned DDS type name, e.g. "gw::rl::v2::EpisodeChunk"
  bool writer = false;    // else a reader
  bool reliable = false;
  bool transient_local = false;
};

// The discovery properties a gwnav participant announces about its process.
inline constexpr std::string_view kHostProperty = "gwnav.host";
inline constexpr std::string_view kPidProperty = "gwnav.pid";

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  uint32_t domain_id() const;
  const std::string& profile() const;
  // Whether the profile runs DDS Security (authentication, access control, encryption).
  bool secure() const;

  // Endpoints for wire type T with its default profile from the topic table, or a named one.
  template <class T>
  Writer<T> MakeWriter(std::string_view writer_profile = {}) {
    return Writer<T>(MakeUntypedWriter(TopicFor<T>(), writer_profile));
  }
  template <class T>
  Reader<T> MakeReader(std::string_view reader_profile = {}) {
    return Reader<T>(MakeUntypedReader(TopicFor<T>(), reader_profile));
  }
  // Same, on a topic name other than the table's (echo topics in tests, namespaced clusters).
  template <class T>
  Writer<T> MakeWriterOnTopic(std::string_view topic_name, std::string_view writer_profile = {}) {
    return Writer<T>(MakeUntypedWriter(TopicFor<T>(), writer_profile, topic_name));
  }
  template <class T>
  Reader<T> MakeReaderOnTopic(std::string_view topic_name, std::string_view reader_profile = {}) {
    return Reader<T>(MakeUntypedReader(TopicFor<T>(), reader_profile, topic_name));
  }

  TransportSummary Transport() const;
  // Remote participants currently alive (discovered and not yet removed or dropped).
  std::vector<DiscoveredParticipant> DiscoveredParticipants() const;
  size_t DiscoveredCount() const;
  // Writers and readers of the remote participants alive now, in discovery order per owner.
  std::vector<DiscoveredEndpoint> DiscoveredEndpoints() const;
  // Blocks until at least `count` remote participants are alive; false on timeout.
  bool WaitForDiscovered(size_t count, std::chrono::milliseconds timeout) const;

 private:
  UntypedWriter MakeUntypedWriter(const TopicDescriptor& topic, std::string_view profile,
                                  std::string_view topic_name = {});
  UntypedReader MakeUntypedReader(const TopicDescriptor& topic, std::string_view profile,
                                  std::string_view topic_name = {});
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace gw::dds
