// gw-monitor: what runs on a DDS domain, in the spirit of `ros2 topic`.
//
//   gw-monitor list                        topics, types, writers and readers, their processes
//   gw-monitor echo TOPIC [--once] [--field NAME] [--csv]
//   gw-monitor hz TOPIC [--window N]       rate: average, min, max, std dev of the periods
//   gw-monitor bw TOPIC [--window N]       bytes/s, message size mean / min / max
//   gw-monitor status [--once]             every process: role, id, state, heartbeat age, ...
//   gw-monitor serve [--run-dir D] [--port 8765] [--bind 127.0.0.1]   the live web dashboard
//
// TOPIC is a full name (gw/rl/PolicyWeights) or its last part (PolicyWeights). Every reader is
// best effort, so a monitor never slows a writer. Common flags: --domain, --transport,
// --security-dir (role "monitor" under DDS Security), --duration-s (stop after that long),
// --nice (default 10: a monitor yields the CPU to the processes it watches).
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>

#include "deploy/monitor/dashboard/serve_verb.h"
#include "deploy/monitor/monitor_verbs.h"
#include "deploy/monitor/topic_catalog.h"
#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/config/config_loader.h"
#include "idl/dds/participant.h"

namespace {

const gw::monitor::TopicEntry& TopicArgument(const std::string& verb,
                                             const gw::deploy::CommandLine& command) {
  const auto& args = command.positional();
  if (args.size() != 1) {
    throw gw::deploy::UsageError("'" + verb + "' expects one TOPIC (one of " +
                                 gw::monitor::KnownTopicNames() + ")");
  }
  const gw::monitor::TopicEntry* topic = gw::monitor::FindTopic(args[0]);
  if (!topic) {
    throw gw::deploy::UsageError("unknown topic '" + args[0] +
                                 "' (known: " + gw::monitor::KnownTopicNames() + ")");
  }
  return *topic;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-monitor", "Shows the topics and processes of a DDS domain.");
  cli.AddFlag("domain", "N", "DDS domain id", "0");
  cli.AddFlag("transport", "PROFILE", "DDS transport profile (loopback, local, secure)",
              "loopback");
  cli.AddFlag("security-dir", "DIR", "PKI folder of deploy/pki.sh for the secure profile");
  cli.AddFlag("dds-peers", "A,B,...",
              "multihost profile: every host's IPv4 address (default $GWNAV_DDS_PEERS)");
  cli.AddFlag("dds-address", "ADDR", "multihost profile: this host's address among the peers");
  cli.AddFlag("duration-s", "S", "stop after S seconds (0: at Ctrl-C)", "0");
  cli.AddFlag("nice", "N",
              "nice value 0-19 of the whole monitor: an observer yields the CPU to the run", "10");
  cli.AddFlag("log-level", "LEVEL", std::string(gw::deploy::kLogLevels), "warn");
  const std::string topic_help = "the topic: gw/rl/PolicyWeights or PolicyWeights";

  auto& list = cli.AddSubcommand("list", "Lists every topic with its type, writers and readers.");
  list.AddFlag("discovery-s", "S", "time given to discovery before printing", "2");

  auto& echo = cli.AddSubcommand("echo", "Prints a topic's samples.");
  echo.AllowPositional("TOPIC", topic_help);
  echo.AddSwitch("once", "print the first sample, then exit (1 if none came in --duration-s)");
  echo.AddFlag("field", "NAME", "print only this field");
  echo.AddSwitch("csv", "one CSV row per sample, after a header");

  auto& hz = cli.AddSubcommand("hz", "Prints a topic's rate every second.");
  hz.AllowPositional("TOPIC", topic_help);
  hz.AddFlag("window", "N", "samples in the window", "100");

  auto& bw = cli.AddSubcommand("bw", "Prints a topic's bandwidth every second.");
  bw.AllowPositional("TOPIC", topic_help);
  bw.AddFlag("window", "N", "samples in the window", "100");

  auto& status = cli.AddSubcommand("status", "A live table of every process on the domain.");
  status.AddSwitch("once", "print one table after --discovery-s, then exit");
  status.AddFlag("discovery-s", "S", "with --once: time to gather heartbeats", "3");
  status.AddFlag("period-s", "S", "redraw period", "1");

  auto& serve = cli.AddSubcommand("serve", "Serves the live web dashboard.");
  serve.AddFlag("run-dir", "D", "the training run whose history the page starts with");
  serve.AddFlag("port", "PORT", "TCP port (0: any free one, printed)", "8765");
  serve.AddFlag("bind", "ADDRESS",
                "address to listen on; anything but 127.0.0.1 lets other machines read the page",
                "127.0.0.1");
  serve.AddFlag("tracker-config", "F", "the tracker's config, to place the wire on a frame",
                gw::deploy::DefaultConfigPath("tracker"));

  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-monitor", -1, cli.Get("log-level"));
    gw::deploy::ShutdownSignal::Install();
    // Before any thread starts (DDS's threads inherit it): on a machine the run keeps busy, a
    // monitor at nice 0 would take its CPU from the learner, which paces the whole cluster.
    const int nice_value = static_cast<int>(cli.GetInt("nice", 0, 19));
    if (::setpriority(PRIO_PROCESS, 0, nice_value) != 0) {
      spdlog::warn("cannot set nice {}: {}", nice_value, std::strerror(errno));
    }
    const auto& command = cli.chosen();
    gw::monitor::VerbOptions options;
    options.duration_s = cli.GetDouble("duration-s");
    if (options.duration_s < 0) throw gw::deploy::UsageError("--duration-s must be >= 0");
    if (cli.subcommand() == "list" || cli.subcommand() == "status") {
      options.discovery_s = command.GetDouble("discovery-s");
      if (!(options.discovery_s >= 0)) throw gw::deploy::UsageError("--discovery-s must be >= 0");
    }
    if (cli.subcommand() == "status") {
      options.period_s = command.GetDouble("period-s");
      if (!(options.period_s > 0)) throw gw::deploy::UsageError("--period-s must be > 0");
      options.clear_screen = ::isatty(STDOUT_FILENO) && !command.GetSwitch("once");
    }
    if (cli.subcommand() == "echo" || cli.subcommand() == "status") {
      options.once = command.GetSwitch("once");
    }
    if (cli.subcommand() == "echo") {
      options.field = command.Get("field");
      options.csv = command.GetSwitch("csv");
    }
    if (cli.subcommand() == "hz" || cli.subcommand() == "bw") {
      options.window = static_cast<size_t>(command.GetInt("window", 2, 1000000));
    }
    const gw::monitor::TopicEntry* topic = nullptr;
    if (cli.subcommand() == "echo" || cli.subcommand() == "hz" || cli.subcommand() == "bw") {
      topic = &TopicArgument(cli.subcommand(), command);
    }

    // The dashboard's inputs are checked before the domain is joined: a bad run directory or
    // tracker config starts nothing.
    gw::monitor::ServeOptions serve_options;
    if (cli.subcommand() == "serve") {
      serve_options.run_dir = command.Get("run-dir");
      if (!serve_options.run_dir.empty()) {
        serve_options.history = gw::monitor::LoadRunHistory(serve_options.run_dir);
      }
      gw::config::LoadConfigFile(command.Get("tracker-config"), &serve_options.tracker);
      serve_options.dashboard.port = static_cast<int>(command.GetInt("port", 0, 65535));
      serve_options.dashboard.bind = command.Get("bind");
      serve_options.duration_s = options.duration_s;
      if (serve_options.dashboard.bind != "127.0.0.1") {
        std::cerr << "gw-monitor: serving on " << serve_options.dashboard.bind
                  << ": anyone who reaches this address and port can read the dashboard\n";
      }
    }

    gw::dds::ParticipantOptions po;
    po.domain_id = static_cast<uint32_t>(cli.GetInt("domain", 0, gw::dds::kMaxDomainId));
    po.profile = cli.Get("transport");
    po.name = "monitor:" + std::to_string(::getpid());
    po.role = "monitor";
    po.security_dir = cli.Get("security-dir");
    po.peer_addresses = cli.GetList("dds-peers");
    if (cli.IsSet("dds-peers") && po.peer_addresses.empty()) {
      throw gw::deploy::UsageError("--dds-peers expects A,B,...");
    }
    po.host_address = cli.Get("dds-address");
    gw::dds::Participant participant(po);
    if (cli.subcommand() == "list") return gw::monitor::ListVerb(participant, options, std::cout);
    if (cli.subcommand() == "echo") {
      return gw::monitor::EchoVerb(participant, *topic, options, std::cout);
    }
    if (cli.subcommand() == "serve") {
      return gw::monitor::ServeVerb(participant, serve_options, std::cout);
    }
    if (cli.subcommand() == "hz")
      return gw::monitor::HzVerb(participant, *topic, options, std::cout);
    if (cli.subcommand() == "bw")
      return gw::monitor::BwVerb(participant, *topic, options, std::cout);
    return gw::monitor::StatusVerb(participant, options, std::cout);
  });
}
