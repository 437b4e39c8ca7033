// gw-teleop: the operator's console for the wire manipulator, in a plain terminal (works over
// ssh): keys jog, rotate, stop, e-stop, reset, home and give control back
// (manipulator_agent/node/teleop_keys.h); one status line shows ManipulatorState live.
//
//   gw-teleop [--domain N] [--transport P] [--jog-mm-s V] [--jog-rad-s W]
// It writes ManipulatorCommand as an operator (source "teleop", the strength-100 writer): its
// first command takes control from the policy, which gets it back only with the key g. A jog
// lasts while its key repeats (a terminal cannot tell when a key is released): 0.6 s after the
// last repeat the wire is stopped. Quitting (q, Ctrl-C) stops the wire first.
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/sample_stats.h"
#include "idl/dds/participant.h"
#include "idl/dds/testbench_names.h"
#include "manipulator_agent/node/teleop_keys.h"

namespace {

namespace tb = gw::tb::v2;
using Clock = std::chrono::steady_clock;
using gw::manipulator::TeleopKey;

// Raw keys, no echo; the terminal's settings come back however the program ends.
class RawTerminal {
 public:
  RawTerminal() {
    if (!isatty(STDIN_FILENO))
      throw gw::deploy::UsageError("gw-teleop needs a terminal on its standard input");
    tcgetattr(STDIN_FILENO, &saved_);
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO | ISIG);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  }
  ~RawTerminal() {
    tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
    std::printf("\n");
  }

 private:
  termios saved_{};
};

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-teleop", "The operator's console for the wire manipulator.");
  cli.AddFlag("domain", "N", "DDS domain id", "0");
  cli.AddFlag("transport", "PROFILE", "DDS transport profile (loopback, local, secure)",
              "loopback");
  cli.AddFlag("security-dir", "DIR", "PKI folder of deploy/pki.sh for the secure profile");
  cli.AddFlag("jog-mm-s", "V", "jog speed", "2");
  cli.AddFlag("jog-rad-s", "W", "jog rotation speed", "1");
  cli.AddFlag("log-level", "LEVEL", std::string(gw::deploy::kLogLevels), "warn");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    gw::deploy::InitLogging("gw-teleop", -1, cli.Get("log-level"));
    const double jog_v = cli.GetDouble("jog-mm-s"), jog_w = cli.GetDouble("jog-rad-s");
    if (!(jog_v > 0) || !(jog_w > 0)) throw gw::deploy::UsageError("jog speeds must be > 0");
    gw::dds::ParticipantOptions po;
    po.domain_id = static_cast<uint32_t>(cli.GetInt("domain", 0, gw::dds::kMaxDomainId));
    po.profile = cli.Get("transport");
    po.name = "teleop";
    po.role = "teleop";
    po.security_dir = cli.Get("security-dir");
    RawTerminal terminal;
    gw::dds::Participant participant(po);
    auto writer =
        participant.MakeWriter<tb::ManipulatorCommand>("manipulator_command_safety_writer");
    auto states = participant.MakeReader<tb::ManipulatorState>();
    std::printf(
        "gw-teleop: arrows/wasd jog and rotate, space stop, e E-STOP, r reset, h home, "
        "g give back to the policy, q quit\r\n");
    uint64_t seq = 0;
    auto send = [&](tb::CommandMode mode, double v = 0, double w = 0) {
      tb::ManipulatorCommand c;
      c.seq(++seq);
      c.stamp_s(gw::deploy::EpochSeconds());
      c.mode(mode);
      c.translation_mm_s(static_cast<float>(v));
      c.rotation_rad_s(static_cast<float>(w));
      c.source("teleop");
      writer.Write(c);
    };
    double v = 0, w = 0;
    bool jogging = false;
    Clock::time_point last_key, last_sent;
    std::string rest;
    tb::ManipulatorState state;
    bool have_state = false;
    while (true) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      ::poll(&p, 1, 50);
      char buffer[64];
      const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
      bool quit = false;
      for (TeleopKey key : gw::manipulator::ParseTeleopKeys(
               n > 0 ? std::string(buffer, static_cast<size_t>(n)) : std::string(), &rest)) {
        last_key = Clock::now();
        switch (key) {
          case TeleopKey::kInsert:
            v = jog_v, w = 0, jogging = true;
            break;
          case TeleopKey::kRetract:
            v = -jog_v, w = 0, jogging = true;
            break;
          case TeleopKey::kRotatePlus:
            v = 0, w = jog_w, jogging = true;
            break;
          case TeleopKey::kRotateMinus:
            v = 0, w = -jog_w, jogging = true;
            break;
          case TeleopKey::kStop:
            jogging = false, send(tb::COMMAND_STOP);
            break;
          case TeleopKey::kEstop:
            jogging = false, send(tb::COMMAND_ESTOP);
            break;
          case TeleopKey::kResetEstop:
            send(tb::COMMAND_RESET_ESTOP);
            break;
          case TeleopKey::kHome:
            jogging = false, send(tb::COMMAND_HOME);
            break;
          case TeleopKey::kRelease:
            jogging = false, send(tb::COMMAND_RELEASE);
            break;
          case TeleopKey::kQuit:
            quit = true;
            break;
        }
      }
      if (quit) break;
      const auto now = Clock::now();
      if (jogging && now - last_key > std::chrono::milliseconds(600)) {
        jogging = false;
        send(tb::COMMAND_STOP);
      }
      if (jogging && now - last_sent > std::chrono::milliseconds(100)) {
        send(tb::COMMAND_VELOCITY, v, w);
        last_sent = now;
      }
      while (auto s = states.TakeNext()) {
        state = *s;
        have_state = true;
      }
      if (have_state) {
        std::printf("\r\033[K%-13s %s%s  %7.2f mm  %6.2f rad  %6.2f mm/s  %5.2f rad/s  %s  %s",
                    gw::dds::ManipulatorModeName(state.mode()),
                    state.homed() ? "homed" : "NOT HOMED", state.estop_latched() ? " E-STOP" : "",
                    state.inserted_mm(), state.rotation_rad(), state.translation_speed_mm_s(),
                    state.rotation_speed_rad_s(),
                    state.operator_in_control() ? "operator" : "policy",
                    state.fault().empty() ? state.reason().c_str() : state.fault().c_str());
      } else {
        std::printf("\r\033[Kwaiting for gw-manipulator on domain %u ...", po.domain_id);
      }
      std::fflush(stdout);
    }
    send(tb::COMMAND_STOP);
    writer.WaitForAcknowledgments(std::chrono::milliseconds(500));
    return 0;
  });
}
