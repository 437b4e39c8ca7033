// gw-config: checks and prints gwnav process configurations without starting a process.
//
//   gw-config check ROLE [FILE]   validate FILE (default: the role's default config); exit 0
//                                 if valid, 1 with every problem as file:line:col otherwise
//   gw-config print ROLE [FILE]   print the effective configuration
//   gw-config roles               list the roles
#include <iostream>
#include <map>
#include <memory>

#include "actor_worker/simulated/actor_worker_config.h"
#include "deploy/runtime/command_line.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "learner/learning/learner_config.h"
#include "manipulator_agent/manipulator_agent_config.h"
#include "manipulator_agent/twin/twin_gaps.h"
#include "tracker/core/tracker_config.h"

namespace {

namespace pb = google::protobuf;
using gw::config::ConfigChecker;

struct Role {
  std::unique_ptr<pb::Message> (*make)();
  void (*check)(const pb::Message&, ConfigChecker&);
};

template <class Config, void (*Check)(const Config&, ConfigChecker&)>
Role MakeRole() {
  return Role{[]() -> std::unique_ptr<pb::Message> { return std::make_unique<Config>(); },
              [](const pb::Message& m, ConfigChecker& c) {
                Check(static_cast<const Config&>(m), c);
              }};
}

const std::map<std::string, Role>& Roles() {
  static const std::map<std::string, Role> roles = {
      {"learner", MakeRole<gw::config::LearnerConfig, gw::learner::CheckLearnerConfig>()},
      {"actor_worker",
       MakeRole<gw::config::ActorWorkerConfig, gw::actor::CheckActorWorkerConfig>()},
      {"tracker", MakeRole<gw::config::TrackerConfig, gw::tracker::CheckTrackerConfig>()},
      {"manipulator_agent", MakeRole<gw::config::ManipulatorAgentConfig,
                                     gw::manipulator::CheckManipulatorAgentConfig>()},
      // The digital twin's gaps; its default is the ideal preset, twin_bench.pbtxt the other.
      {"twin", MakeRole<gw::config::TwinConfig, gw::manipulator::CheckTwinConfig>()},
  };
  return roles;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-config", "Checks or prints a gwnav process configuration.");
  const std::string role_help =
      "the role (gw-config roles lists them), then the config FILE (default: the role's default)";
  gw::deploy::CommandLine& check = cli.AddSubcommand("check", "Validates a config file.");
  check.AllowPositional("ROLE", role_help);
  gw::deploy::CommandLine& print =
      cli.AddSubcommand("print", "Prints the effective configuration, every field included.");
  print.AllowPositional("ROLE", role_help);
  cli.AddSubcommand("roles", "Lists the roles.");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    if (cli.subcommand() == "roles") {
      for (const auto& [name, role] : Roles()) std::cout << name << "\n";
      return 0;
    }
    const auto& args = cli.chosen().positional();
    if (args.empty() || args.size() > 2)
      throw gw::deploy::UsageError("expected ROLE [FILE] after '" + cli.subcommand() + "'");
    const auto it = Roles().find(args[0]);
    if (it == Roles().end()) {
      throw gw::deploy::UsageError("unknown role '" + args[0] + "' (gw-config roles lists them)");
    }
    const std::string path = args.size() == 2 ? args[1] : gw::deploy::DefaultConfigPath(args[0]);
    auto config = it->second.make();
    gw::config::LoadConfigFile(path, config.get(), [&](ConfigChecker& checker) {
      it->second.check(*config, checker);
    });
    if (cli.subcommand() == "print") {
      std::cout << gw::config::ConfigToText(*config);
    } else {
      std::cout << path << ": ok\n";
    }
    return 0;
  });
}
