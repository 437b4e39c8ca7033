// Participant, writers and readers over Fast DDS 2.9 (see participant.h, writer.h, reader.h).
// All Fast DDS entity code lives in this file: each translation unit that includes the DDS
// headers costs about 9 s to compile on a 2-core machine.
#include "idl/dds/participant.h"

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "idl/config/dds.pb.h"
#include "idl/dds/participant_addresses.h"
#include "idl/dds/participant_security.h"

namespace gw::dds {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

frtps::Duration_t ToDuration(std::chrono::milliseconds timeout) {
  return frtps::Duration_t(static_cast<double>(std::max<int64_t>(timeout.count(), 0)) * 1e-3);
}

std::string ToString(const frtps::rtps::Locator_t& locator) {
  std::ostringstream out;
  out << locator;
  return out.str();
}

template <class List>
std::vector<std::string> LocatorStrings(const List& list) {
  std::vector<std::string> out;
  for (const auto& locator : list) out.push_back(ToString(locator));
  return out;
}

// Waits on `cv` until pred() or timeout; the mutex guards only the wait itself.
template <class Pred>
bool WaitUntil(std::mutex& mutex, std::condition_variable& cv, std::chrono::milliseconds timeout,
               Pred pred) {
  std::unique_lock lock(mutex);
  return cv.wait_for(lock, timeout, pred);
}

// Loads the profiles file once per process and path. Fast DDS keeps profiles in a process-wide
// registry; loading the same file twice would fail on duplicate profile names.
void EnsureProfilesLoaded(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard lock(mutex);
  if (loaded.count(path)) return;
  // Must be set before the factory first looks for DEFAULT_FASTRTPS_PROFILES.xml.
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
  if (std::getenv("ROS_DISCOVERY_SERVER")) {
    spdlog::warn("ROS_DISCOVERY_SERVER is set: Fast DDS turns every participant into a "
                 "discovery client of it; unset it unless you mean to use that server");
  }
  if (!std::filesystem::is_regular_file(path)) {
    throw DdsError("DDS profiles file not found: " + path +
                   " (set GWNAV_QOS_PROFILES or --dds-profiles to the gwnav qos_profiles.xml)");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS profiles file " + path + " could not be parsed (see the Fast DDS "
                   "XML parser error above)");
  }
  loaded.insert(path);
}

}  // namespace

ParticipantOptions ParticipantOptionsFor(const gw::config::DdsConfig& dds, std::string role,
                                         std::string name) {
  ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(dds.domain_id());
  options.profile = dds.transport_profile();
  options.profiles_file = dds.profiles_file();
  options.security_dir = dds.security_dir();
  options.peer_addresses.assign(dds.peer_addresses().begin(), dds.peer_addresses().end());
  options.host_address = dds.host_address();
  options.name = name.empty() ? role : std::move(name);
  options.role = std::move(role);
  return options;
}

std::string ResolveProfilesFile() {
  if (const char* env = std::getenv("GWNAV_QOS_PROFILES"); env && *env) return env;
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const auto beside = exe.parent_path().parent_path() / "share/gwnav/qos_profiles.xml";
    if (std::filesystem::is_regular_file(beside)) return beside.string();
  }
  return GWNAV_SOURCE_QOS_PROFILES;
}

// ---------------------------------------------------------------------------------------------
// Participant internals, shared by the Participant object and every endpoint made from it.

namespace detail {

std::string GuidPrefixString(const frtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream text;
  text << prefix;
  return text.str();
}

// Endpoint discovery data (ReaderProxyData, WriterProxyData) as a DiscoveredEndpoint.
template <class ProxyData>
DiscoveredEndpoint EndpointFrom(const ProxyData& data, bool writer) {
  DiscoveredEndpoint endpoint;
  endpoint.participant_guid_prefix = GuidPrefixString(data.guid().guidPrefix);
  endpoint.topic_name = data.topicName().to_string();
  endpoint.type_name = data.typeName().to_string();
  endpoint.writer = writer;
  endpoint.reliable = data.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  endpoint.transient_local = data.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  return endpoint;
}

class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant* /*self*/,
                                frtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = frtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string guid = GuidPrefixString(info.info.m_guid.guidPrefix);
    {
      std::lock_guard lock(mutex_);
      if (info.status == Status::DISCOVERED_PARTICIPANT ||
          info.status == Status::CHANGED_QOS_PARTICIPANT) {
        DiscoveredParticipant peer;
        peer.name = info.info.m_participantName.to_string();
        peer.guid_prefix = guid;
        for (const auto* list : {&info.info.metatraffic_locators, &info.info.default_locators}) {
          for (const auto& locator : list->unicast) {
            peer.unicast_locators.push_back(ToString(locator));
          }
          for (const auto& locator : list->multicast) {
            peer.multicast_locators.push_back(ToString(locator));
          }
        }
        for (const auto& property : info.info.m_properties) {
          if (property.first() == kHostProperty) peer.host = property.second();
          if (property.first() == kPidProperty) {
            peer.pid = std::strtoll(property.second().c_str(), nullptr, 10);
          }
        }
        peers_[guid] = std::move(peer);
      } else {
        peers_.erase(guid);
        endpoints_.erase(guid);
      }
    }
    cv_.notify_all();
  }
  void on_subscriber_discovery(fdds::DomainParticipant* /*self*/,
                               frtps::rtps::ReaderDiscoveryInfo&& info) override {
    using Status = frtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
    Update(info.info.guid(), EndpointFrom(info.info, false), info.status != Status::REMOVED_READER);
  }
  void on_publisher_discovery(fdds::DomainParticipant* /*self*/,
                              frtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = frtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    Update(info.info.guid(), EndpointFrom(info.info, true), info.status != Status::REMOVED_WRITER);
  }

  std::vector<DiscoveredEndpoint> Endpoints() const {
    std::lock_guard lock(mutex_);
    std::vector<DiscoveredEndpoint> out;
    for (const auto& [participant, endpoints] : endpoints_) {
      for (const auto& [guid, endpoint] : endpoints) out.push_back(endpoint);
    }
    return out;
  }

  std::vector<DiscoveredParticipant> Peers() const {
    std::lock_guard lock(mutex_);
    std::vector<DiscoveredParticipant> out;
    for (const auto& [guid, peer] : peers_) out.push_back(peer);
    return out;
  }
  size_t Count() const {
    std::lock_guard lock(mutex_);
    return peers_.size();
  }
  bool WaitFor(size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return peers_.size() >= count; });
  }

 private:
  void Update(const frtps::rtps::GUID_t& guid, DiscoveredEndpoint endpoint, bool alive) {
    std::ostringstream key;
    key << guid;
    std::lock_guard lock(mutex_);
    if (alive) {
      endpoints_[endpoint.participant_guid_prefix][key.str()] = std::move(endpoint);
    } else if (auto it = endpoints_.find(endpoint.participant_guid_prefix);
               it != endpoints_.end()) {
      it->second.erase(key.str());
    }
  }

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, DiscoveredParticipant> peers_;
  // participant guid prefix -> endpoint guid -> endpoint
  std::map<std::string, std::map<std::string, DiscoveredEndpoint>> endpoints_;
};

struct ParticipantCore {
  ParticipantOptions options;
  bool secure = false;
  DiscoveryListener discovery;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::mutex topics_mutex;
  std::map<std::string, fdds::Topic*> topics;

  ~ParticipantCore() {
    if (!participant) return;  // construction failed before anything existed
    // Every endpoint is gone (each held a shared_ptr to this core). Detach the listener first,
    // with no lock of ours held, then delete the entities from the inside out.
    participant->set_listener(nullptr);
    for (auto& [name, topic] : topics) participant->delete_topic(topic);
    if (publisher) participant->delete_publisher(publisher);
    if (subscriber) participant->delete_subscriber(subscriber);
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  fdds::Topic* TopicNamed(const TopicDescriptor& descriptor, std::string_view topic_name) {
    std::lock_guard lock(topics_mutex);
    const std::string name(topic_name.empty() ? descriptor.topic_name : topic_name);
    if (auto it = topics.find(name); it != topics.end()) return it->second;
    fdds::TypeSupport type(descriptor.make_type_support());
    const std::string type_name = type.get_type_name();
    if (!participant->find_type(type_name).get() &&
        type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("could not register DDS type " + type_name);
    }
    fdds::Topic* topic = participant->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!topic) {
      throw DdsError("could not create DDS topic '" + name + "' of type " + type_name +
                     " (is the name already used with another type?)");
    }
    topics[name] = topic;
    return topic;
  }
};

}  // namespace detail

namespace {

// Under DDS Security a refused endpoint is almost always a missing grant: say so.
std::string AccessHint(const detail::ParticipantCore& core, const std::string& verb) {
  if (!core.secure) return "";
  return ": DDS Security does not let role '" + core.options.role + "' " + verb +
         " it (its grant in " + core.options.security_dir + "/permissions.p7s)";
}

// Adds the role's credentials to a secure profile's QoS; refuses a PKI folder for a profile
// without security. Returns whether the profile is secure.
bool ApplySecurity(const ParticipantOptions& options, fdds::DomainParticipantQos* qos) {
  auto& properties = qos->properties().properties();
  const bool secure = std::any_of(properties.begin(), properties.end(),
                                  [](const auto& p) { return p.name() == kAuthPluginProperty; });
  if (!secure) {
    if (!options.security_dir.empty()) {
      throw DdsError("DDS transport profile '" + options.profile + "' has no DDS Security, " +
                     "but a PKI folder was given (" + options.security_dir +
                     "): use --transport secure or drop the folder");
    }
    return false;
  }
  if (options.security_dir.empty()) {
    throw DdsError("DDS transport profile '" + options.profile + "' runs DDS Security and " +
                   "needs a PKI folder (--security-dir D or dds.security_dir; make one with " +
                   "deploy/pki.sh create --out D)");
  }
  for (auto& [name, value] :
       SecurityProperties(SecurityFilesFor(options.security_dir, options.role))) {
    properties.emplace_back(name, value);
  }
  return true;
}

// A multi-host profile (kMultihostProperty) binds, announces and listens on this host's address
// and asks the cluster's hosts first; any other profile keeps its XML addresses and refuses
// peers, so nothing leaves loopback unless a multi-host profile is chosen. Returns the host's
// address, empty for other profiles.
std::string ApplyHostAddresses(const ParticipantOptions& options, fdds::DomainParticipantQos* qos) {
  const auto& properties = qos->properties().properties();
  const bool multihost = std::any_of(properties.begin(), properties.end(), [](const auto& p) {
    return p.name() == kMultihostProperty && p.value() == "true";
  });
  std::vector<std::string> peers = options.peer_addresses;
  std::string host_address = options.host_address;
  if (!multihost) {
    if (!peers.empty() || !host_address.empty()) {
      throw DdsError("DDS transport profile '" + options.profile + "' is not a multi-host " +
                     "profile, but peer or host addresses were given: use --transport " +
                     "multihost or drop them");
    }
    return {};
  }
  if (peers.empty()) {
    if (const char* env = std::getenv(kPeersEnvironment); env && *env) peers = ParsePeerList(env);
    if (const char* env = std::getenv(kHostAddressEnvironment); env && host_address.empty()) {
      host_address = env;
    }
  }
  if (peers.empty()) {
    throw DdsError("DDS transport profile '" + options.profile + "' needs the cluster's peer " +
                   "addresses (--dds-peers A,B,..., dds.peer_addresses or $" +
                   std::string(kPeersEnvironment) + ")");
  }
  for (const auto& peer : peers) CheckUnicastIpv4(peer, "DDS peer address");
  host_address = ChooseHostAddress(peers, host_address, LocalIpv4Addresses());

  namespace rtps = frtps::rtps;
  const auto locator_of = [](const std::string& address) {
    rtps::Locator_t locator;
    locator.kind = LOCATOR_KIND_UDPv4;
    rtps::IPLocator::setIPv4(locator, address);
    return locator;  // port 0: Fast DDS assigns the domain's well-known ports
  };
  auto& builtin = qos->wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(locator_of(host_address));
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.initialPeersList.clear();
  for (const auto& peer : peers) builtin.initialPeersList.push_back(locator_of(peer));
  qos->wire_protocol().default_unicast_locator_list.clear();
  qos->wire_protocol().default_unicast_locator_list.push_back(locator_of(host_address));
  qos->wire_protocol().default_multicast_locator_list.clear();
  // The profile's UDP descriptors are shared with every participant made from the profile:
  // whitelist a copy.
  bool has_udp = false;
  for (auto& transport : qos->transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
            transport)) {
      auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
      copy->interfaceWhiteList = {host_address};
      transport = copy;
      has_udp = true;
    }
  }
  if (!has_udp || qos->transport().use_builtin_transports) {
    throw DdsError("multi-host DDS profile '" + options.profile +
                   "' must use only its own "
                   "UDPv4 transport (useBuiltinTransports false)");
  }
  return host_address;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Writer

class WriterListener : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    {
      std::lock_guard lock(mutex);
      matched = status.current_count;
    }
    cv.notify_all();
  }
  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus&) override {
    ++deadlines_missed;
  }
  void on_offered_incompatible_qos(fdds::DataWriter* writer,
                                   const fdds::OfferedIncompatibleQosStatus& status) override {
    spdlog::warn("writer on '{}': a reader requested incompatible QoS (policy id {}); they will "
                 "not communicate", writer->get_topic()->get_name(), status.last_policy_id);
  }

  std::mutex mutex;
  std::condition_variable cv;
  int matched = 0;
  std::atomic<uint64_t> deadlines_missed{0};
};

struct UntypedWriter::Impl {
  std::shared_ptr<detail::ParticipantCore> core;
  fdds::DataWriter* writer = nullptr;
  WriterListener listener;
  std::chrono::nanoseconds max_blocking{0};  // the profile's reliability max_blocking_time

  ~Impl() {
    if (!writer) return;
    writer->set_listener(nullptr);
    core->publisher->delete_datawriter(writer);
  }
};

UntypedWriter::UntypedWriter(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
UntypedWriter::UntypedWriter(UntypedWriter&&) noexcept = default;
UntypedWriter& UntypedWriter::operator=(UntypedWriter&&) noexcept = default;
UntypedWriter::~UntypedWriter() = default;

bool UntypedWriter::Write(const void* sample) {
  // Fast DDS 2.9.1's KEEP_ALL writer that has to wait for an acknowledgement to free a slot
  // returns RETCODE_TIMEOUT the moment the acknowledgement comes, long before
  // max_blocking_time (measured: after 0.1-6 ms, once per 8 chunks of a flooded EpisodeChunk
  // writer); the next attempt goes through. Retried here until max_blocking_time has passed,
  // so false means what it says: the readers held the writer back that long. (A writer held
  // back by a full reader blocks inside write() until the deadline; measured without this
  // retry, no chunk of a 192-chunk flood was refused three times in a row.)
  const auto deadline = std::chrono::steady_clock::now() + impl_->max_blocking;
  while (true) {
    const ReturnCode_t rc = impl_->writer->write(const_cast<void*>(sample), fdds::HANDLE_NIL);
    if (rc == ReturnCode_t::RETCODE_OK) return true;
    if (rc != ReturnCode_t::RETCODE_TIMEOUT || std::chrono::steady_clock::now() >= deadline) {
      return false;
    }
  }
}
int UntypedWriter::MatchedReaders() const {
  std::lock_guard lock(impl_->listener.mutex);
  return impl_->listener.matched;
}
bool UntypedWriter::WaitForMatchedReaders(int count, std::chrono::milliseconds timeout) const {
  auto& l = impl_->listener;
  return WaitUntil(l.mutex, l.cv, timeout, [&] { return l.matched >= count; });
}
bool UntypedWriter::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  return impl_->writer->wait_for_acknowledgments(ToDuration(timeout)) == ReturnCode_t::RETCODE_OK;
}
void UntypedWriter::AssertLiveliness() { impl_->writer->assert_liveliness(); }
uint64_t UntypedWriter::DeadlinesMissed() const { return impl_->listener.deadlines_missed; }

// ---------------------------------------------------------------------------------------------
// Reader

class ReaderListener : public fdds::DataReaderListener {
 public:
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    {
      std::lock_guard lock(mutex);
      matched = status.current_count;
    }
    cv.notify_all();
  }
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change > 0) liveliness_lost += status.not_alive_count_change;
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus&) override {
    ++deadlines_missed;
  }
  void on_requested_incompatible_qos(fdds::DataReader* reader,
                                     const fdds::RequestedIncompatibleQosStatus& status) override {
    spdlog::warn("reader on '{}': a writer offers incompatible QoS (policy id {}); they will "
                 "not communicate", reader->get_topicdescription()->get_name(),
                 status.last_policy_id);
  }

  std::mutex mutex;
  std::condition_variable cv;
  int matched = 0;
  std::atomic<uint64_t> liveliness_lost{0};
  std::atomic<uint64_t> deadlines_missed{0};
};

struct UntypedReader::Impl {
  std::shared_ptr<detail::ParticipantCore> core;
  fdds::DataReader* reader = nullptr;
  ReaderListener listener;

  ~Impl() {
    if (!reader) return;
    reader->set_listener(nullptr);
    core->subscriber->delete_datareader(reader);
  }
};

UntypedReader::UntypedReader(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
UntypedReader::UntypedReader(UntypedReader&&) noexcept = default;
UntypedReader& UntypedReader::operator=(UntypedReader&&) noexcept = default;
UntypedReader::~UntypedReader() = default;

bool UntypedReader::TakeNext(void* sample, int64_t* source_timestamp_ns) {
  fdds::SampleInfo info;
  while (impl_->reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;  // dispose / unregister notification: no payload
    if (source_timestamp_ns) *source_timestamp_ns = info.source_timestamp.to_ns();
    return true;
  }
  return false;
}
bool UntypedReader::WaitForData(std::chrono::milliseconds timeout) {
  return impl_->reader->wait_for_unread_message(ToDuration(timeout));
}
int UntypedReader::MatchedWriters() const {
  std::lock_guard lock(impl_->listener.mutex);
  return impl_->listener.matched;
}
bool UntypedReader::WaitForMatchedWriters(int count, std::chrono::milliseconds timeout) const {
  auto& l = impl_->listener;
  return WaitUntil(l.mutex, l.cv, timeout, [&] { return l.matched >= count; });
}
LivelinessCounts UntypedReader::Liveliness() const {
  fdds::LivelinessChangedStatus status;
  impl_->reader->get_liveliness_changed_status(status);
  return {status.alive_count, status.not_alive_count, impl_->listener.liveliness_lost.load()};
}
uint64_t UntypedReader::SamplesLost() const {
  fdds::SampleLostStatus status;
  impl_->reader->get_sample_lost_status(status);
  return static_cast<uint64_t>(status.total_count);
}
uint64_t UntypedReader::DeadlinesMissed() const { return impl_->listener.deadlines_missed; }

// ---------------------------------------------------------------------------------------------
// Participant

Participant::Participant(const ParticipantOptions& options) {
  if (options.domain_id > kMaxDomainId) {
    throw DdsError("DDS domain id must be in 0.." + std::to_string(kMaxDomainId) + ", got " +
                   std::to_string(options.domain_id));
  }
  const std::string profiles_file =
      options.profiles_file.empty() ? ResolveProfilesFile() : options.profiles_file;
  EnsureProfilesLoaded(profiles_file);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("unknown DDS transport profile '" + options.profile + "' in " + profiles_file +
                   " (expected a <participant profile_name=...>, e.g. loopback or local)");
  }
  if (!options.name.empty()) qos.name(options.name);
  // Who is behind this participant, for monitors (propagated: sent in discovery).
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  // On several hosts the address tells the machines apart (namespaces share one hostname).
  const std::string host_address = ApplyHostAddresses(options, &qos);
  std::string host_name(host);
  if (!host_address.empty()) host_name.append("@").append(host_address);
  qos.properties().properties().emplace_back(std::string(kHostProperty), host_name, true);
  qos.properties().properties().emplace_back(std::string(kPidProperty), std::to_string(::getpid()),
                                             true);
  const bool secure = ApplySecurity(options, &qos);

  auto core = std::make_shared<detail::ParticipantCore>();
  core->options = options;
  core->options.profiles_file = profiles_file;
  core->secure = secure;
  // If anything below throws, ~ParticipantCore deletes whatever was created.
  core->participant = factory->create_participant(options.domain_id, qos, &core->discovery,
                                                  fdds::StatusMask::none());
  if (!core->participant && secure) {
    // Fast DDS validates the local credentials here and logs the reason above.
    throw DdsError("DDS Security refused the credentials of role '" + options.role + "' in " +
                   options.security_dir + " on domain " + std::to_string(options.domain_id) +
                   ": a certificate expired or not yet valid, not signed by identity_ca.pem, a "
                   "key that does not match, or permissions without a valid grant for this "
                   "role on this domain (deploy/pki.sh check " +
                   options.security_dir + " says which)");
  }
  if (!core->participant) {
    throw DdsError("could not create a DDS participant on domain " +
                   std::to_string(options.domain_id) + " with profile '" + options.profile + "'");
  }
  core->publisher = core->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  core->subscriber = core->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!core->publisher || !core->subscriber) {
    throw DdsError("could not create a DDS publisher/subscriber on domain " +
                   std::to_string(options.domain_id));
  }
  core_ = std::move(core);
}

Participant::~Participant() = default;

uint32_t Participant::domain_id() const { return core_->options.domain_id; }
const std::string& Participant::profile() const { return core_->options.profile; }
bool Participant::secure() const { return core_->secure; }

UntypedWriter Participant::MakeUntypedWriter(const TopicDescriptor& descriptor,
                                             std::string_view profile,
                                             std::string_view topic_name) {
  fdds::Topic* topic = core_->TopicNamed(descriptor, topic_name);
  const std::string profile_name(profile.empty() ? descriptor.writer_profile : profile);
  fdds::DataWriterQos probe;
  if (core_->publisher->get_datawriter_qos_from_profile(profile_name, probe) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("unknown DDS writer profile '" + profile_name + "' in " +
                   core_->options.profiles_file);
  }
  auto impl = std::make_shared<UntypedWriter::Impl>();
  impl->core = core_;
  impl->writer = core_->publisher->create_datawriter_with_profile(topic, profile_name,
                                                                  &impl->listener);
  if (!impl->writer) {
    throw DdsError("could not create a DDS writer on '" + topic->get_name() + "' with profile '" +
                   profile_name + "'" + AccessHint(*core_, "publish"));
  }
  const auto& blocking = probe.reliability().max_blocking_time;
  impl->max_blocking =
      std::chrono::seconds(blocking.seconds) + std::chrono::nanoseconds(blocking.nanosec);
  return UntypedWriter(std::move(impl));
}

UntypedReader Participant::MakeUntypedReader(const TopicDescriptor& descriptor,
                                             std::string_view profile,
                                             std::string_view topic_name) {
  fdds::Topic* topic = core_->TopicNamed(descriptor, topic_name);
  const std::string profile_name(profile.empty() ? descriptor.reader_profile : profile);
  fdds::DataReaderQos probe;
  if (core_->subscriber->get_datareader_qos_from_profile(profile_name, probe) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("unknown DDS reader profile '" + profile_name + "' in " +
                   core_->options.profiles_file);
  }
  auto impl = std::make_shared<UntypedReader::Impl>();
  impl->core = core_;
  impl->reader = core_->subscriber->create_datareader_with_profile(topic, profile_name,
                                                                   &impl->listener);
  if (!impl->reader) {
    throw DdsError("could not create a DDS reader on '" + topic->get_name() + "' with profile '" +
                   profile_name + "'" + AccessHint(*core_, "subscribe to"));
  }
  return UntypedReader(std::move(impl));
}

TransportSummary Participant::Transport() const {
  const fdds::DomainParticipantQos qos = core_->participant->get_qos();
  TransportSummary summary;
  summary.builtin_transports = qos.transport().use_builtin_transports;
  for (const auto& descriptor : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
            descriptor)) {
      std::string text = "UDPv4 interfaces=[";
      for (size_t i = 0; i < udp->interfaceWhiteList.size(); ++i) {
        text += (i ? "," : "") + udp->interfaceWhiteList[i];
      }
      summary.transports.push_back(text + "]");
    } else if (auto shm = std::dynamic_pointer_cast<
                   eprosima::fastdds::rtps::SharedMemTransportDescriptor>(descriptor)) {
      summary.transports.push_back("SHM segment=" + std::to_string(shm->segment_size()));
    } else {
      summary.transports.push_back("other");
    }
  }
  const auto& builtin = qos.wire_protocol().builtin;
  summary.metatraffic_unicast = LocatorStrings(builtin.metatrafficUnicastLocatorList);
  summary.metatraffic_multicast = LocatorStrings(builtin.metatrafficMulticastLocatorList);
  summary.initial_peers = LocatorStrings(builtin.initialPeersList);
  summary.default_unicast = LocatorStrings(qos.wire_protocol().default_unicast_locator_list);
  summary.default_multicast = LocatorStrings(qos.wire_protocol().default_multicast_locator_list);
  return summary;
}

std::vector<DiscoveredParticipant> Participant::DiscoveredParticipants() const {
  return core_->discovery.Peers();
}
size_t Participant::DiscoveredCount() const { return core_->discovery.Count(); }
std::vector<DiscoveredEndpoint> Participant::DiscoveredEndpoints() const {
  return core_->discovery.Endpoints();
}
bool Participant::WaitForDiscovered(size_t count, std::chrono::milliseconds timeout) const {
  return core_->discovery.WaitFor(count, timeout);
}

}  // namespace gw::dds
