// gw-device-emu: a wire manipulator that speaks docs/device_protocol.md on a pseudo-terminal,
// so the serial backend runs end to end without hardware. It prints the terminal's path
// ("device on /dev/pts/N") and writes it to --path-file; gw-manipulator --serial-device PATH
// talks to it as to a USB-serial device.
//
//   gw-device-emu [--path-file F] [--link PATH] [--seconds S] [--backlash-mm B] [--watchdog-ms W]
//                 [--silent-after-s S] [--garbage-after-s S] [--close-after-s S]
//                 [--fault-after-s S] [--force-sensor] [--obstacle-at-mm MM]
// The fault options make it stop answering, answer garbage, close the terminal (the port
// disappears) or report an encoder fault after S seconds, to test the host. Ends after
// --seconds (default: never) or on SIGINT / SIGTERM; exit 0.
#include <spdlog/spdlog.h>

#include <chrono>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/shutdown_signal.h"
#include "manipulator_agent/device/device_firmware.h"
#include "manipulator_agent/device/pty_port.h"

namespace {

double Flag(const gw::deploy::CommandLine& cli, const char* name) {
  return cli.IsSet(name) ? cli.GetDouble(name) : -1.0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-device-emu",
                              "A wire manipulator on a pseudo-terminal (the device protocol).");
  cli.AddFlag("path-file", "FILE", "write the terminal's path here");
  cli.AddFlag("link", "PATH",
              "a symbolic link at PATH to the terminal, replaced atomically: a stable port name "
              "for a device that is restarted (as /dev/ttyUSB0 stays when a cable is replugged)");
  cli.AddFlag("seconds", "S", "end after S seconds");
  cli.AddFlag("backlash-mm", "MM", "backlash between carriage and wire", "0");
  cli.AddFlag("watchdog-ms", "MS", "the device watchdog until the host sets it", "250");
  cli.AddFlag("silent-after-s", "S", "stop answering after S seconds");
  cli.AddFlag("garbage-after-s", "S", "answer garbage after S seconds");
  cli.AddFlag("close-after-s", "S", "close the terminal after S seconds (the port disappears)");
  cli.AddFlag("fault-after-s", "S", "report an encoder fault after S seconds");
  cli.AddSwitch("force-sensor", "report the base force");
  cli.AddFlag("obstacle-at-mm", "MM",
              "an obstacle the wire meets past MM from the min switch: the base force grows "
              "0.1 N per mm beyond it (with --force-sensor)");
  cli.AddFlag("log-level", "LEVEL", std::string(gw::deploy::kLogLevels), "info");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-device-emu", -1, cli.Get("log-level"));
    gw::deploy::ShutdownSignal::Install();
    gw::manipulator::PtyPort port(cli.IsSet("path-file") ? cli.Get("path-file") : "",
                                  cli.IsSet("link") ? cli.Get("link") : "");
    spdlog::info("device on {}", port.path());
    gw::manipulator::RampMotionSettings motion;
    motion.backlash_mm = cli.GetDouble("backlash-mm");
    gw::manipulator::FirmwareSettings settings;
    settings.watchdog_ms = static_cast<uint16_t>(cli.GetInt("watchdog-ms", 20, 2000));
    settings.force_sensor = cli.GetSwitch("force-sensor");
    motion.force_sensor = settings.force_sensor;
    if (cli.IsSet("obstacle-at-mm")) motion.obstacle_at_mm = cli.GetDouble("obstacle-at-mm");
    const auto start = std::chrono::steady_clock::now();
    auto now_ms = [&] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(
                 std::chrono::steady_clock::now() - start)
          .count();
    };
    gw::manipulator::DeviceFirmware firmware(
        std::make_unique<gw::manipulator::RampMotionModel>(motion), settings, now_ms());
    const double seconds = Flag(cli, "seconds"), silent_after = Flag(cli, "silent-after-s"),
                 garbage_after = Flag(cli, "garbage-after-s"),
                 close_after = Flag(cli, "close-after-s"), fault_after = Flag(cli, "fault-after-s");
    auto after = [&](double s) { return s >= 0 && now_ms() >= s * 1000; };
    uint8_t buffer[512];
    while (!gw::deploy::ShutdownSignal::Requested() && !after(seconds)) {
      if (after(close_after)) {
        spdlog::warn("closing the terminal (--close-after-s)");
        break;
      }
      if (after(silent_after)) firmware.Silence(true);
      if (after(garbage_after)) firmware.AnswerGarbage(true);
      if (after(fault_after)) firmware.InjectFaults(gw::manipulator::protocol::fault_bit::kEncoder);
      const size_t n = port.Read(buffer, sizeof buffer, 1);
      if (n > 0) firmware.Receive(buffer, n, now_ms());
      firmware.Tick(now_ms());
      port.Write(firmware.TakeOutput());
    }
    spdlog::info("device off ({} frames, {} velocities, {} watchdog stops, {} e-stops)",
                 firmware.counters().frames, firmware.counters().velocities,
                 firmware.counters().watchdog_stops, firmware.counters().estops);
    return 0;
  });
}
