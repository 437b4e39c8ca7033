#include "deploy/runtime/process_config.h"

#include <filesystem>
#include <iostream>

#include "deploy/runtime/logging.h"
#include "idl/config/dds.pb.h"

namespace gw::deploy {

namespace pb = google::protobuf;

void AddProcessFlags(CommandLine& cli, const std::string& role) {
  cli.AddFlag("config", "FILE", "configuration in protobuf text format", DefaultConfigPath(role));
  AddDomainFlags(cli);
  cli.AddFlag("log-level", "LEVEL", std::string(kLogLevels), "info");
}

void AddDomainFlags(CommandLine& cli) {
  cli.AddFlag("domain", "N", "DDS domain id 0-232 (overrides dds.domain_id)");
  cli.AddFlag("transport", "PROFILE",
              "DDS transport profile: loopback, local or secure (overrides dds.transport_profile)");
  cli.AddFlag("security-dir", "DIR",
              "PKI folder of deploy/pki.sh for the secure profile (overrides dds.security_dir)");
  cli.AddFlag("dds-peers", "A,B,...",
              "multihost profile: every host's IPv4 address (overrides dds.peer_addresses)");
  cli.AddFlag("dds-address", "ADDR",
              "multihost profile: this host's address among the peers (overrides "
              "dds.host_address; default: the peer this machine has)");
  cli.AddSwitch("print-config", "print the effective configuration and exit");
}

std::string DefaultConfigPath(const std::string& role) {
  const std::string file = role + ".pbtxt";
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const auto beside = exe.parent_path().parent_path() / "share/gwnav/config" / file;
    if (std::filesystem::is_regular_file(beside)) return beside.string();
  }
  return std::string(GWNAV_SOURCE_CONFIG_DIR) + "/" + file;
}

ConfigAction LoadProcessConfig(const CommandLine& cli, const std::string& role, pb::Message* config,
                               const gw::config::ExtraChecks& extra,
                               const std::function<void()>& apply_flags) {
  const std::string path = cli.Get("config").empty() ? DefaultConfigPath(role) : cli.Get("config");
  gw::config::LoadConfigFile(path, config, extra);

  const pb::FieldDescriptor* dds_field = config->GetDescriptor()->FindFieldByName("dds");
  const bool has_dds = dds_field && dds_field->message_type() ==
                                        gw::config::DdsConfig::descriptor();
  const bool dds_flags = cli.IsSet("domain") || cli.IsSet("transport") ||
                         cli.IsSet("security-dir") || cli.IsSet("dds-peers") ||
                         cli.IsSet("dds-address");
  if (dds_flags && !has_dds) {
    throw UsageError("--domain/--transport/--security-dir/--dds-peers/--dds-address: the " + role +
                     " config has no dds section");
  }
  if (has_dds) {
    auto* dds = static_cast<gw::config::DdsConfig*>(
        config->GetReflection()->MutableMessage(config, dds_field));
    if (cli.IsSet("domain")) dds->set_domain_id(static_cast<int32_t>(cli.GetInt("domain", 0, 232)));
    if (cli.IsSet("transport")) {
      if (cli.Get("transport").empty()) throw UsageError("--transport expects a profile name");
      dds->set_transport_profile(cli.Get("transport"));
    }
    if (cli.IsSet("security-dir")) {
      if (cli.Get("security-dir").empty()) throw UsageError("--security-dir expects a folder");
      dds->set_security_dir(cli.Get("security-dir"));
    }
    if (cli.IsSet("dds-peers")) {
      // Split only; the participant checks each address when it starts.
      dds->clear_peer_addresses();
      for (const std::string& peer : cli.GetList("dds-peers")) dds->add_peer_addresses(peer);
      if (dds->peer_addresses().empty()) throw UsageError("--dds-peers expects A,B,...");
    }
    if (cli.IsSet("dds-address")) dds->set_host_address(cli.Get("dds-address"));
  }
  if (apply_flags) {
    apply_flags();
    // The flags may have changed what the file's checks passed: check the result again.
    gw::config::ConfigChecker checker(path + " with the command line's flags", *config, nullptr);
    gw::config::CheckBounds(*config, checker);
    if (extra) extra(checker);
    if (!checker.problems().empty()) throw gw::config::ConfigError(checker.problems());
  }
  if (cli.GetSwitch("print-config")) {
    std::cout << "# effective " << role << " configuration (from " << path << ")\n"
              << gw::config::ConfigToText(*config);
    return ConfigAction::kPrinted;
  }
  return ConfigAction::kRun;
}

}  // namespace gw::deploy
