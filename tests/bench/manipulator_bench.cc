// manipulator_bench: the safety layer's timing, end to end, with the process a user runs
// (`gw-manipulator`, default config, serial backend) and the device emulated in this process on
// a pseudo-terminal, so the device's receive times and the commands' write times share a clock.
//
//   command_to_device_ms   ManipulatorCommand written -> the first VELOCITY frame that responds
//                          to it (the safety layer's ramp may take more than one frame to reach
//                          a command; its first step is what this measures) decoded by the
//                          device (p50, p99); the commands step by 0.001 mm/s
//   watchdog_stop_max_ms   the last command written -> the device decelerating (its first
//                          velocity below the commanded one), the worst of --trials trials;
//                          bound: two control periods (266.7 ms)
//   watchdog_standstill_max_ms   ... -> the carriage standing (the stop plus the deceleration
//                          from 5 mm/s at 50 mm/s^2, 100 ms)
//   estop_ms               COMMAND_ESTOP written -> the ESTOP frame decoded by the device
//   state_rate_hz          ManipulatorState samples per second
//   platform_wakeup_late_* how late a thread of this process, at a real-time priority above all
//                          others here, woke from a 1 ms sleep during the latency series: the
//                          machine's own stalls (a VM's host descheduling it), which no process on
//                          it can be faster than
//   command_to_device_outside_stalls_*  the same latency over the commands whose way to the
//                          device overlapped no such stall (woken > 1 ms late): what the
//                          manipulator adds on a machine that does not stall
// Prints one JSON object; progress goes to stderr.
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/run_main.h"
#include "deploy/runtime/sample_stats.h"
#include "idl/dds/participant.h"
#include "manipulator_agent/device/device_firmware.h"
#include "manipulator_agent/device/pty_port.h"
#include "tests/support/child_process.h"

namespace {

namespace t = gw::testing;
namespace tb = gw::tb::v2;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// The device: firmware on the master side of a pseudo-terminal, on its own thread, recording
// when each velocity and e-stop arrived and when the carriage last moved.
class EmulatedDevice {
 public:
  EmulatedDevice() : port_("", "") {
    thread_ = std::thread([this] {
      // A device's firmware runs on its own microcontroller, never behind the host's processes:
      // real-time priority where allowed stands for that.
      sched_param param{};
      param.sched_priority = 30;
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      Loop();
    });
  }
  ~EmulatedDevice() {
    stop_ = true;
    thread_.join();
  }
  const std::string& path() const { return port_.path(); }

  struct Velocity {
    float value;
    Clock::time_point at;
  };
  std::vector<Velocity> velocities() {
    std::lock_guard<std::mutex> lock(mutex_);
    return velocities_;
  }
  std::vector<Clock::time_point> estops() {
    std::lock_guard<std::mutex> lock(mutex_);
    return estops_;
  }
  // When the carriage was last seen moving (translation or rotation).
  Clock::time_point last_moving() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_moving_;
  }
  bool moving() {
    std::lock_guard<std::mutex> lock(mutex_);
    return moving_;
  }

 private:
  void Loop() {
    const auto start = Clock::now();
    auto now_ms = [&] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count();
    };
    gw::manipulator::DeviceFirmware firmware(
        std::make_unique<gw::manipulator::RampMotionModel>(gw::manipulator::RampMotionSettings{}),
        gw::manipulator::FirmwareSettings{}, now_ms());
    uint8_t buffer[512];
    uint64_t velocities = 0, estops = 0;
    while (!stop_) {
      const size_t n = port_.Read(buffer, sizeof buffer, 1);
      if (n > 0) {
        firmware.Receive(buffer, n, now_ms());
        const auto at = Clock::now();
        std::lock_guard<std::mutex> lock(mutex_);
        if (firmware.counters().velocities != velocities) {
          velocities = firmware.counters().velocities;
          velocities_.push_back({firmware.last_velocity().translation_mm_s, at});
        }
        if (firmware.counters().estops != estops) {
          estops = firmware.counters().estops;
          estops_.push_back(at);
        }
      }
      firmware.Tick(now_ms());
      const auto m = firmware.motion();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        moving_ = m.translation_speed_mm_s != 0 || m.rotation_speed_rad_s != 0;
        if (moving_) last_moving_ = Clock::now();
      }
      port_.Write(firmware.TakeOutput());
    }
  }

  gw::manipulator::PtyPort port_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<Velocity> velocities_;
  std::vector<Clock::time_point> estops_;
  Clock::time_point last_moving_;
  bool moving_ = false;
};

// The machine itself: a thread at a real-time priority above every thread of the manipulator
// and the device, that sleeps 1 ms at a time and records how late it woke. A virtual machine's
// vCPU can be descheduled by its host for milliseconds, and nothing running on it is faster than
// that; a command whose way to the device overlaps such a stall is counted apart.
class PlatformProbe {
 public:
  struct Stall {
    Clock::time_point begin, end;
  };
  static constexpr double kStallLateMs = 1.0;  // woke more than 1 ms after its 1 ms sleep

  PlatformProbe() {
    thread_ = std::thread([this] {
      sched_param param{};
      param.sched_priority = 40;
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      while (!stop_) {
        const auto before = Clock::now();
        std::this_thread::sleep_for(1ms);
        const auto after = Clock::now();
        late_ms_.push_back(Ms(after - before) - 1.0);
        if (late_ms_.back() > kStallLateMs) stalls_.push_back({before, after});
      }
    });
  }
  ~PlatformProbe() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  // After Stop().
  const std::vector<double>& late_ms() const { return late_ms_; }
  bool StalledDuring(Clock::time_point begin, Clock::time_point end) const {
    for (const Stall& s : stalls_)
      if (s.begin < end && s.end > begin) return true;
    return false;
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<double> late_ms_;
  std::vector<Stall> stalls_;
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("manipulator_bench",
                              "The manipulator's command latency, watchdog and e-stop timing.");
  cli.AddFlag("domain", "N", "DDS domain id", "79");
  cli.AddFlag("commands", "N", "velocity commands in the latency series (25 per second)", "1000");
  cli.AddFlag("trials", "N", "watchdog trials", "100");
  cli.AddFlag("estop-trials", "N", "e-stop trials", "30");
  return gw::deploy::RunMain(cli, argc, argv, [&] {
    const int domain = static_cast<int>(cli.GetInt("domain", 0, gw::dds::kMaxDomainId));
    const int commands = static_cast<int>(cli.GetInt("commands", 1, 100000));
    const int trials = static_cast<int>(cli.GetInt("trials", 1, 10000));
    const int estop_trials = static_cast<int>(cli.GetInt("estop-trials", 1, 10000));
    EmulatedDevice device;
    const std::string dir = t::MakeTempDir("manipulator_bench");
    t::ChildProcess manipulator(
        {t::ExecutableDir() + "/gw-manipulator", "--domain", std::to_string(domain),
         "--serial-device", device.path(), "--log-level", "warn"},
        dir + "/manipulator.log");
    gw::dds::ParticipantOptions po;
    po.domain_id = static_cast<uint32_t>(domain);
    po.name = "manipulator_bench";
    gw::dds::Participant participant(po);
    auto policy = participant.MakeWriter<tb::ManipulatorCommand>();
    auto op = participant.MakeWriter<tb::ManipulatorCommand>("manipulator_command_safety_writer");
    auto tracking = participant.MakeWriter<tb::TrackingPoints>();
    auto states = participant.MakeReader<tb::ManipulatorState>();
    if (!policy.WaitForMatchedReaders(1, 30s) || !states.WaitForMatchedWriters(1, 30s))
      throw std::runtime_error("gw-manipulator did not join:\n" + manipulator.Output());
    uint64_t policy_seq = 0, op_seq = 0;
    auto send = [&](gw::dds::Writer<tb::ManipulatorCommand>& w, uint64_t* seq, tb::CommandMode mode,
                    const char* source, float v) {
      tb::ManipulatorCommand c;
      c.seq(++*seq);
      c.mode(mode);
      c.source(source);
      c.translation_mm_s(v);
      // Before the write: delivery can finish before Write() returns, so a stamp taken after it
      // would miss the frame that answers this command.
      const auto at = Clock::now();
      w.Write(c);
      return at;
    };
    tb::TrackingPoints valid;
    valid.tip_valid(true);
    // Sends `each` and a valid TrackingPoints every `period` for `seconds`.
    auto for_a_while = [&](double seconds, std::chrono::milliseconds period, auto each) {
      const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(seconds));
      while (Clock::now() < end) {
        each();
        tracking.Write(valid);
        std::this_thread::sleep_for(period);
      }
    };
    auto newest_state = [&] {
      tb::ManipulatorState s;
      while (auto x = states.TakeNext()) s = *x;
      return s;
    };
    // Both directions matched: a state came, and the reader had a moment to match our writers
    // (a command written before that is lost: the profile keeps commands for 100 ms only).
    if (!states.WaitTakeNext(30s))
      throw std::runtime_error("no ManipulatorState:\n" + manipulator.Output());
    std::this_thread::sleep_for(300ms);
    bool homed = false;
    for (int attempt = 0; attempt < 3 && !homed; ++attempt) {
      send(policy, &policy_seq, tb::COMMAND_HOME, "policy", 0);
      for_a_while(2.5, 50ms, [] {});
      homed = newest_state().homed();
    }
    if (!homed) throw std::runtime_error("no homing:\n" + manipulator.Output());

    // 1. Command to device: small steps, each passed through the ramp at once.
    std::fprintf(stderr, "[manipulator_bench] command -> device\n");
    std::vector<std::pair<float, Clock::time_point>> written;
    float value = 1.0f;
    // At 1 mm/s first: the ramp from standstill takes 20 ms, and is not what is measured.
    for_a_while(0.5, 40ms,
                [&] { send(policy, &policy_seq, tb::COMMAND_VELOCITY, "policy", value); });
    PlatformProbe probe;
    for_a_while(commands * 0.04, 40ms, [&] {
      value += 0.001f;
      written.push_back({value, send(policy, &policy_seq, tb::COMMAND_VELOCITY, "policy", value)});
    });
    probe.Stop();
    std::vector<double> latency_ms, latency_quiet_ms;
    const auto received = device.velocities();
    float previous = 1.0f;
    for (const auto& [v, at] : written) {
      for (const auto& r : received) {
        if (r.at >= at && r.value > previous) {
          latency_ms.push_back(Ms(r.at - at));
          if (!probe.StalledDuring(at, r.at)) latency_quiet_ms.push_back(latency_ms.back());
          break;
        }
      }
      previous = v;
    }
    send(policy, &policy_seq, tb::COMMAND_STOP, "policy", 0);
    for_a_while(0.5, 50ms, [] {});

    // 2. The watchdog: moving, then no more commands.
    std::fprintf(stderr, "[manipulator_bench] watchdog, %d trials\n", trials);
    double watchdog_max_ms = 0, standstill_max_ms = 0;
    int watchdog_within = 0;
    for (int k = 0; k < trials; ++k) {
      const float v = (k % 2 == 0) ? 5.0f : -5.0f;
      Clock::time_point last;
      for_a_while(0.3, 50ms,
                  [&] { last = send(policy, &policy_seq, tb::COMMAND_VELOCITY, "policy", v); });
      // Wait until the carriage stands.
      const auto give_up = Clock::now() + 2s;
      while (Clock::now() < give_up && (device.moving() || device.last_moving() < last)) {
        tracking.Write(valid);
        std::this_thread::sleep_for(2ms);
      }
      standstill_max_ms = std::max(standstill_max_ms, Ms(device.last_moving() - last));
      double stop_ms = -1;
      for (const auto& r : device.velocities()) {
        if (r.at > last && std::abs(r.value) < std::abs(v) - 1e-4f) {
          stop_ms = Ms(r.at - last);
          break;
        }
      }
      if (stop_ms < 0) stop_ms = 1e9;  // never decelerated: reported as a failure
      watchdog_max_ms = std::max(watchdog_max_ms, stop_ms);
      watchdog_within += stop_ms <= 2 * 1000.0 / 7.5 ? 1 : 0;
      if ((k + 1) % 20 == 0)
        std::fprintf(stderr, "[manipulator_bench] %d / %d, worst %.1f ms\n", k + 1, trials,
                     watchdog_max_ms);
    }

    // 3. The e-stop.
    std::fprintf(stderr, "[manipulator_bench] e-stop, %d trials\n", estop_trials);
    std::vector<double> estop_ms;
    for (int k = 0; k < estop_trials; ++k) {
      for_a_while(0.3, 40ms, [&] {
        send(policy, &policy_seq, tb::COMMAND_VELOCITY, "policy", (k % 2 == 0) ? 4.0f : -4.0f);
      });
      const size_t before = device.estops().size();
      const auto at = send(policy, &policy_seq, tb::COMMAND_ESTOP, "policy", 0);
      const auto give_up = Clock::now() + 1s;
      while (device.estops().size() == before && Clock::now() < give_up)
        std::this_thread::sleep_for(1ms);
      const auto e = device.estops();
      if (e.size() > before) estop_ms.push_back(Ms(e.back() - at));
      for_a_while(0.2, 50ms, [] {});
      send(op, &op_seq, tb::COMMAND_RESET_ESTOP, "bench", 0);
      for_a_while(0.2, 50ms, [] {});
      send(op, &op_seq, tb::COMMAND_RELEASE, "bench", 0);
      for_a_while(0.1, 50ms, [] {});
    }

    // 4. The state rate.
    int count = 0;
    const auto rate_start = Clock::now();
    while (Clock::now() - rate_start < 3s) {
      if (states.WaitTakeNext(10ms)) ++count;
    }
    manipulator.Signal(SIGTERM);
    manipulator.WaitExit(10s);
    char json[1280];
    std::snprintf(json, sizeof json,
                  "{\"benchmark\": \"manipulator_bench\", \"backend\": \"serial (pty)\", "
                  "\"commands\": %zu, \"matched\": %zu, \"command_to_device_p50_ms\": %.2f, "
                  "\"command_to_device_p99_ms\": %.2f, \"command_to_device_max_ms\": %.2f, "
                  "\"watchdog_trials\": %d, \"watchdog_within_bound\": %d, "
                  "\"watchdog_stop_max_ms\": %.1f, \"watchdog_bound_ms\": 266.7, "
                  "\"watchdog_standstill_max_ms\": %.1f, "
                  "\"estop_trials\": %zu, \"estop_p50_ms\": %.2f, \"estop_p99_ms\": %.2f, "
                  "\"state_rate_hz\": %.1f, \"platform_wakeup_late_p99_ms\": %.2f, "
                  "\"platform_wakeup_late_max_ms\": %.2f, \"commands_outside_platform_stalls\": "
                  "%zu, \"command_to_device_outside_stalls_p99_ms\": %.2f, "
                  "\"command_to_device_outside_stalls_max_ms\": %.2f}\n",
                  written.size(), latency_ms.size(), gw::deploy::Quantile(latency_ms, 0.5),
                  gw::deploy::Quantile(latency_ms, 0.99), gw::deploy::Quantile(latency_ms, 1.0),
                  trials, watchdog_within, watchdog_max_ms, standstill_max_ms, estop_ms.size(),
                  gw::deploy::Quantile(estop_ms, 0.5), gw::deploy::Quantile(estop_ms, 0.99),
                  count / 3.0, gw::deploy::Quantile(probe.late_ms(), 0.99),
                  gw::deploy::Quantile(probe.late_ms(), 1.0), latency_quiet_ms.size(),
                  gw::deploy::Quantile(latency_quiet_ms, 0.99),
                  gw::deploy::Quantile(latency_quiet_ms, 1.0));
    std::cout << json;
    return 0;
  });
}
