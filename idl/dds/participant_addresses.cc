#include "idl/dds/participant_addresses.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <memory>

#include "deploy/runtime/command_line.h"
#include "idl/dds/participant.h"

namespace gw::dds {

namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& item : items) {
    if (!text.empty()) text.append(", ");
    text.append(item);
  }
  return text.empty() ? std::string("none") : text;
}

}  // namespace

std::vector<std::string> ParsePeerList(std::string_view list) {
  std::vector<std::string> peers;
  if (!gw::deploy::SplitCommaList(list, &peers) || peers.empty()) {
    throw DdsError("DDS peer list '" + std::string(list) +
                   "' has an empty entry (expected comma-separated IPv4 addresses)");
  }
  return peers;
}

void CheckUnicastIpv4(const std::string& address, std::string_view what) {
  in_addr parsed{};
  if (::inet_pton(AF_INET, address.c_str(), &parsed) != 1) {
    throw DdsError(std::string(what) + " '" + address + "' is not a dotted IPv4 address");
  }
  const uint32_t host_order = ntohl(parsed.s_addr);
  if (host_order == 0 || host_order == 0xffffffffu || (host_order >> 28) == 0xe) {
    throw DdsError(std::string(what) + " '" + address +
                   "' is not a unicast address (0.0.0.0, broadcast and multicast are refused)");
  }
}

std::vector<std::string> LocalIpv4Addresses() {
  ifaddrs* raw = nullptr;
  if (::getifaddrs(&raw) != 0) return {};
  std::unique_ptr<ifaddrs, decltype(&::freeifaddrs)> list(raw, &::freeifaddrs);
  std::vector<std::string> addresses;
  for (const ifaddrs* it = raw; it; it = it->ifa_next) {
    if (!it->ifa_addr || it->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(it->ifa_addr);
    if (::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text)) addresses.emplace_back(text);
  }
  return addresses;
}

std::string ChooseHostAddress(const std::vector<std::string>& peers,
                              const std::string& explicit_address,
                              const std::vector<std::string>& local) {
  const auto is_local = [&](const std::string& a) {
    return std::find(local.begin(), local.end(), a) != local.end();
  };
  if (!explicit_address.empty()) {
    CheckUnicastIpv4(explicit_address, "DDS host address");
    if (!is_local(explicit_address)) {
      throw DdsError("DDS host address " + explicit_address +
                     " is not an address of this machine (its interfaces have: " + Join(local) +
                     ")");
    }
    return explicit_address;
  }
  std::vector<std::string> mine;
  for (const auto& peer : peers) {
    if (is_local(peer) && std::find(mine.begin(), mine.end(), peer) == mine.end()) {
      mine.push_back(peer);
    }
  }
  if (mine.size() == 1) return mine.front();
  if (mine.empty()) {
    throw DdsError("none of the DDS peer addresses (" + Join(peers) +
                   ") is an address of this machine (its interfaces have: " + Join(local) +
                   "): add this host's address to the peers, or name it with --dds-address");
  }
  throw DdsError("several DDS peer addresses are this machine's (" + Join(mine) +
                 "): name the one to use with --dds-address");
}

}  // namespace gw::dds
