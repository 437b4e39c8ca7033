// gw-manipulator: the wire manipulator agent (manipulator_agent/node/manipulator_node.h).
//
//   gw-manipulator [--config F] [--domain N] [--transport P] [--backend simulated|serial]
//                  [--serial-device /dev/ttyUSB0]
// SIGINT / SIGTERM: the device gets STOP, the process ends (exit 0). SIGUSR1: e-stop (latched).
// Exit codes: 0 done, 1 runtime error (DDS, the serial port), 2 usage or config error.
#include <signal.h>

#include <atomic>

#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/shutdown_signal.h"
#include "manipulator_agent/manipulator_agent_config.h"
#include "manipulator_agent/node/manipulator_node.h"

namespace {

std::atomic<bool> g_local_estop{false};

void OnEstopSignal(int) { g_local_estop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-manipulator",
                              "The wire manipulator agent: commands through the safety layer to "
                              "the device.");
  gw::deploy::AddProcessFlags(cli, "manipulator_agent");
  cli.AddFlag("backend", "simulated|serial", "overrides backend");
  cli.AddFlag("serial-device", "PATH", "overrides serial_device (and selects the serial backend)");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-manipulator", -1, cli.Get("log-level"));
    gw::manipulator::ManipulatorNodeOptions options;
    auto& config = options.config;
    const auto apply_flags = [&] {
      using Config = gw::config::ManipulatorAgentConfig;
      if (cli.IsSet("backend")) {
        const std::string backend = cli.Get("backend");
        if (backend != "simulated" && backend != "serial")
          throw gw::deploy::UsageError("--backend expects simulated or serial, got '" + backend +
                                       "'");
        config.set_backend(backend == "serial" ? Config::SERIAL : Config::SIMULATED);
      }
      if (cli.IsSet("serial-device")) {
        config.set_serial_device(cli.Get("serial-device"));
        if (!cli.IsSet("backend")) config.set_backend(Config::SERIAL);
      }
    };
    if (gw::deploy::LoadProcessConfig(
            cli, "manipulator_agent", &config,
            [&](gw::config::ConfigChecker& c) {
              gw::manipulator::CheckManipulatorAgentConfig(config, c);
            },
            apply_flags) == gw::deploy::ConfigAction::kPrinted) {
      return 0;
    }
    gw::deploy::ShutdownSignal::Install();
    struct sigaction action {};
    action.sa_handler = OnEstopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGUSR1, &action, nullptr);
    options.stop_requested = [] { return gw::deploy::ShutdownSignal::Requested(); };
    options.local_estop_requested = [] { return g_local_estop.load(); };
    gw::manipulator::RunManipulatorNode(options);
    return 0;
  });
}
