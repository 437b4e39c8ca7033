// Where a participant of a multi-host profile is reachable, and whom it asks first.
//
// The loopback profiles fix every address in the XML (127.0.0.1). A multi-host profile cannot:
// each host has its own address, and the peers are the hosts of the cluster. Such a profile
// (its XML properties hold kMultihostProperty = "true") takes two things from the process:
//   peer_addresses  every host of the cluster (IPv4); the same list for every process, so one
//                   config serves the whole cluster. Discovery announces to each of them
//                   (unicast initial peers, never multicast).
//   host_address    this host's address among them; empty: the one peer address that one of
//                   this machine's interfaces has (refused when none or several do).
// The participant then binds, announces and listens only on host_address: its UDP transport's
// interface whitelist, metatraffic and default unicast locators are that address.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace gw::dds {

// Marks a <participant> profile as multi-host in idl/wire/qos_profiles.xml.
inline constexpr std::string_view kMultihostProperty = "gwnav.multihost";
// Environment fallbacks for processes without a config (benchmarks, gw-monitor): comma-separated
// peer addresses, and this host's address.
inline constexpr const char* kPeersEnvironment = "GWNAV_DDS_PEERS";
inline constexpr const char* kHostAddressEnvironment = "GWNAV_DDS_ADDRESS";

// "10.0.0.1,10.0.0.2" -> {"10.0.0.1", "10.0.0.2"}; spaces around entries ignored; empty
// entries refused (DdsError naming the list).
std::vector<std::string> ParsePeerList(std::string_view list);

// Throws DdsError unless `address` is a dotted IPv4 unicast address (not 0.0.0.0, multicast or
// broadcast); `what` names it in the message.
void CheckUnicastIpv4(const std::string& address, std::string_view what);

// The IPv4 addresses of this machine's interfaces (getifaddrs), in interface order.
std::vector<std::string> LocalIpv4Addresses();

// This host's address in `peers`: `explicit_address` when given (it must be one of `local`),
// else the single peer that `local` holds. Throws DdsError saying which address was expected.
std::string ChooseHostAddress(const std::vector<std::string>& peers,
                              const std::string& explicit_address,
                              const std::vector<std::string>& local);

}  // namespace gw::dds
