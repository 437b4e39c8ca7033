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
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <spdlog/spdlog.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/shutdown_signal.h"
#include "manipulator_agent/device/device_firmware.h"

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
    int master = -1, slave = -1;
    char name[256] = {0};
    termios raw{};
    cfmakeraw(&raw);
    if (openpty(&master, &slave, name, &raw, nullptr) != 0)
      throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
    spdlog::info("device on {}", name);
    if (cli.IsSet("path-file")) {
      const std::string tmp = cli.Get("path-file") + ".tmp";
      std::ofstream(tmp) << name << "\n";
      std::rename(tmp.c_str(), cli.Get("path-file").c_str());
    }
    if (cli.IsSet("link")) {
      const std::string tmp = cli.Get("link") + ".tmp";
      std::remove(tmp.c_str());
      if (::symlink(name, tmp.c_str()) != 0 ||
          std::rename(tmp.c_str(), cli.Get("link").c_str()) != 0)
        throw std::runtime_error("cannot link " + cli.Get("link") + " to " + name + ": " +
                                 std::strerror(errno));
    }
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
      pollfd p{master, POLLIN, 0};
      ::poll(&p, 1, 1);
      const ssize_t n = ::read(master, buffer, sizeof buffer);
      if (n > 0) firmware.Receive(buffer, static_cast<size_t>(n), now_ms());
      firmware.Tick(now_ms());
      const std::vector<uint8_t> out = firmware.TakeOutput();
      size_t done = 0;
      while (done < out.size()) {
        const ssize_t w = ::write(master, out.data() + done, out.size() - done);
        if (w > 0) {
          done += static_cast<size_t>(w);
        } else {
          break;  // nobody reads (no host yet): the bytes are dropped, as on a real line
        }
      }
    }
    ::close(slave);
    ::close(master);
    // The link goes with the terminal, unless a newer emulator already replaced it.
    if (cli.IsSet("link")) {
      char target[256] = {0};
      if (::readlink(cli.Get("link").c_str(), target, sizeof target - 1) > 0 &&
          std::string(target) == name)
        std::remove(cli.Get("link").c_str());
    }
    spdlog::info("device off ({} frames, {} velocities, {} watchdog stops, {} e-stops)",
                 firmware.counters().frames, firmware.counters().velocities,
                 firmware.counters().watchdog_stops, firmware.counters().estops);
    return 0;
  });
}
