#include "idl/dds/participant_security.h"

#include <algorithm>
#include <filesystem>

#include "idl/dds/participant.h"

namespace gw::dds {

bool IsSecurityRole(std::string_view role) {
  return std::find(kSecurityRoles.begin(), kSecurityRoles.end(), role) != kSecurityRoles.end();
}

SecurityFiles SecurityFilesFor(const std::string& pki_dir, const std::string& role) {
  if (!IsSecurityRole(role)) {
    std::string known;
    for (auto r : kSecurityRoles) known += (known.empty() ? "" : ", ") + std::string(r);
    throw DdsError("DDS Security: '" + role + "' is no role of a secure domain (" + known + ")");
  }
  const std::filesystem::path dir(pki_dir);
  SecurityFiles files;
  files.identity_ca = (dir / "identity_ca.pem").string();
  files.permissions_ca = (dir / "permissions_ca.pem").string();
  files.governance = (dir / "governance.p7s").string();
  files.permissions = (dir / "permissions.p7s").string();
  files.certificate = (dir / "roles" / role / "cert.pem").string();
  files.private_key = (dir / "roles" / role / "key.pem").string();
  for (const std::string* path : {&files.identity_ca, &files.certificate, &files.private_key,
                                  &files.permissions_ca, &files.governance, &files.permissions}) {
    if (!std::filesystem::is_regular_file(*path)) {
      throw DdsError("DDS Security: " + *path + " not found (role '" + role +
                     "'; make the PKI folder with deploy/pki.sh create --out " + pki_dir + ")");
    }
  }
  return files;
}

std::vector<std::pair<std::string, std::string>> SecurityProperties(const SecurityFiles& files) {
  const auto uri = [](const std::string& path) {
    return "file://" + std::filesystem::absolute(path).string();  // "file://" + "/abs/path"
  };
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {pki + "identity_ca", uri(files.identity_ca)},
      {pki + "identity_certificate", uri(files.certificate)},
      {pki + "private_key", uri(files.private_key)},
      {access + "permissions_ca", uri(files.permissions_ca)},
      {access + "governance", uri(files.governance)},
      {access + "permissions", uri(files.permissions)},
  };
}

}  // namespace gw::dds
