// The conventions every gwnav process follows for its configuration and identity:
//   --config FILE         protobuf text config; default share/gwnav/config/<role>.pbtxt
//   --domain N            overrides dds.domain_id
//   --transport PROFILE   overrides dds.transport_profile (loopback, local, secure, multihost)
//   --security-dir DIR    overrides dds.security_dir (the PKI folder of the secure profile)
//   --dds-peers A,B,...   overrides dds.peer_addresses (the hosts of a multihost cluster)
//   --dds-address ADDR    overrides dds.host_address (this host's address among them)
//   --print-config        prints the effective config (after overrides) and exits 0
//   --log-level LEVEL     trace|debug|info|warn|error|off
// A main declares its own flags, calls AddProcessFlags(), parses, then LoadProcessConfig().
#pragma once

#include <google/protobuf/message.h>

#include <functional>
#include <string>

#include "deploy/runtime/command_line.h"
#include "idl/config/config_loader.h"

namespace gw::deploy {

void AddProcessFlags(CommandLine& cli, const std::string& role);
// Only --domain, --transport, --security-dir and --print-config: for the process subcommand of
// a program whose --config and --log-level are program flags shared with its offline
// subcommands.
void AddDomainFlags(CommandLine& cli);

// The default config file of a role: share/gwnav/config/<role>.pbtxt beside bin/, else the copy
// in deploy/config/ of the source tree.
std::string DefaultConfigPath(const std::string& role);

enum class ConfigAction { kRun, kPrinted };

// Loads --config (or the default) into `config`, applies --domain / --transport /
// --security-dir to its "dds" field, then `apply_flags` (a main's own flags that override config
// fields), validates everything (bounds, `extra`, again after apply_flags), and prints it if
// --print-config was given. Throws gw::config::ConfigError (file:line:col messages) or
// UsageError.
ConfigAction LoadProcessConfig(const CommandLine& cli, const std::string& role,
                               google::protobuf::Message* config,
                               const gw::config::ExtraChecks& extra = {},
                               const std::function<void()>& apply_flags = {});

}  // namespace gw::deploy
