// DDS Security credentials of one participant: which files of a PKI folder made by
// deploy/pki.sh a role presents, and the Fast DDS properties that load them.
//
// The folder's layout (deploy/pki.sh writes it; the README's section "Security" explains it):
//   identity_ca.pem             the CA that signs every participant's identity certificate
//   permissions_ca.pem          the CA that signs the governance and the permissions
//   governance.p7s              signed: how each topic is protected (encrypted, signed)
//   permissions.p7s             signed: which role may publish and subscribe to which topic
//   roles/<role>/cert.pem       the role's identity certificate (subject CN=<role>,O=gwnav)
//   roles/<role>/key.pem        its private key (mode 0600)
// The CA keys are not in it (pki.sh keeps them in a folder of their own), so a folder handed to
// a machine lets it act as its roles and nothing more.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gw::dds {

// Every role a participant can have on a secure domain. deploy/pki.sh makes a certificate and
// a grant for each; the security tests check that it does.
inline constexpr std::array<std::string_view, 8> kSecurityRoles = {
    "learner", "actor", "tracker", "testbench", "manipulator", "teleop", "twin", "monitor"};

bool IsSecurityRole(std::string_view role);

struct SecurityFiles {
  std::string identity_ca;
  std::string certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
};

// The files `role` presents from `pki_dir`. Throws DdsError naming the role when it is not one
// of kSecurityRoles, and the first missing file, with the command that makes them.
SecurityFiles SecurityFilesFor(const std::string& pki_dir, const std::string& role);

// The participant properties of the built-in plugins (PKI-DH, Access-Permissions,
// AES-GCM-GMAC) with `files` as their file:// URIs (absolute: file:///etc/...).
std::vector<std::pair<std::string, std::string>> SecurityProperties(const SecurityFiles& files);

// The property that marks a transport profile as secure (its plugin is set in the XML).
inline constexpr std::string_view kAuthPluginProperty = "dds.sec.auth.plugin";

}  // namespace gw::dds
