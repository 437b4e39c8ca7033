// gw-wire-peer: the other process in the wire-contract tests (and a manual diagnostic).
//
//   echo       republishes every sample of every wire type from <topic> on <topic>/echo
//   discover   waits until --expect other participants are discovered, prints "discovered N"
//   weights    publishes one PolicyWeights of --floats parameters (transient-local), then stays
//   status     publishes --instances keyed ActorStatus instances, asserting liveliness
// Every mode prints "ready" once its endpoints exist, runs until SIGINT/SIGTERM or --seconds,
// and then closes its participant cleanly (exit code 0), or 1 if its goal was not reached.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/dds/participant.h"
#include "idl/dds/policy_weights_crc.h"
#include "tests/support/wire_samples.h"

namespace {

using namespace std::chrono_literals;
using gw::deploy::ShutdownSignal;

struct EchoLane {
  virtual ~EchoLane() = default;
  virtual size_t Pump() = 0;
};

template <class T>
struct TypedEcho : EchoLane {
  explicit TypedEcho(gw::dds::Participant& p)
      : reader(p.MakeReader<T>()),
        writer(p.MakeWriterOnTopic<T>(std::string(gw::dds::TopicFor<T>().topic_name) + "/echo")) {}
  size_t Pump() override {
    size_t n = 0;
    while (auto sample = reader.TakeNext()) {
      writer.Write(*sample);
      ++n;
    }
    return n;
  }
  gw::dds::Reader<T> reader;
  gw::dds::Writer<T> writer;
};

// Runs until a stop was requested or the deadline passed, calling step() every period.
template <class Step>
void RunUntilStopped(std::chrono::steady_clock::time_point deadline,
                     std::chrono::milliseconds period, Step step) {
  while (!ShutdownSignal::Requested() && std::chrono::steady_clock::now() < deadline) {
    step();
    ShutdownSignal::WaitFor(period);
  }
}

int RunEcho(gw::dds::Participant& p, std::chrono::steady_clock::time_point deadline) {
  using namespace gw::rl::v2;
  using namespace gw::tb::v2;
  std::vector<std::unique_ptr<EchoLane>> lanes;
  lanes.push_back(std::make_unique<TypedEcho<EpisodeChunk>>(p));
  lanes.push_back(std::make_unique<TypedEcho<PolicyWeights>>(p));
  lanes.push_back(std::make_unique<TypedEcho<ActorStatus>>(p));
  lanes.push_back(std::make_unique<TypedEcho<ActorControl>>(p));
  lanes.push_back(std::make_unique<TypedEcho<EvalResult>>(p));
  lanes.push_back(std::make_unique<TypedEcho<TrainingStats>>(p));
  lanes.push_back(std::make_unique<TypedEcho<IngestGate>>(p));
  lanes.push_back(std::make_unique<TypedEcho<FluoroFrame>>(p));
  lanes.push_back(std::make_unique<TypedEcho<TrackingPoints>>(p));
  lanes.push_back(std::make_unique<TypedEcho<ManipulatorCommand>>(p));
  lanes.push_back(std::make_unique<TypedEcho<ManipulatorState>>(p));
  std::cout << "ready" << std::endl;
  size_t echoed = 0;
  RunUntilStopped(deadline, 2ms, [&] {
    for (auto& lane : lanes) echoed += lane->Pump();
  });
  std::cout << "echoed " << echoed << std::endl;
  return 0;
}

int RunDiscover(gw::dds::Participant& p, size_t expect,
                std::chrono::steady_clock::time_point deadline) {
  std::cout << "ready" << std::endl;
  bool reached = false;
  RunUntilStopped(deadline, 50ms, [&] {
    if (!reached && p.DiscoveredCount() >= expect) {
      reached = true;
      std::cout << "discovered " << p.DiscoveredCount() << std::endl;
    }
  });
  return reached ? 0 : 1;
}

int RunWeights(gw::dds::Participant& p, size_t floats, uint64_t version,
               std::chrono::steady_clock::time_point deadline) {
  auto writer = p.MakeWriter<gw::rl::v2::PolicyWeights>();
  const auto weights = gw::testing::MakePolicyWeights(version, floats);
  std::cout << "ready" << std::endl;
  if (!writer.Write(weights)) {
    std::cout << "write failed" << std::endl;
    return 1;
  }
  std::cout << "published version " << weights.version() << " crc " << weights.crc32()
            << std::endl;
  RunUntilStopped(deadline, 100ms, [] {});
  return 0;
}

int RunStatus(gw::dds::Participant& p, uint32_t instances,
              std::chrono::steady_clock::time_point deadline) {
  auto writer = p.MakeWriter<gw::rl::v2::ActorStatus>();
  std::cout << "ready" << std::endl;
  for (uint32_t id = 0; id < instances; ++id) {
    if (!writer.Write(gw::testing::MakeActorStatus(id, id))) {
      std::cout << "write failed for actor " << id << std::endl;
      return 1;
    }
  }
  std::cout << "published " << instances << std::endl;
  RunUntilStopped(deadline, 500ms, [&] { writer.AssertLiveliness(); });
  return 0;
}

// A policy as a process: HOME, then a velocity every 50 ms with valid TrackingPoints, until
// stopped or killed (the manipulator's watchdog must then stop the wire).
int RunDrive(gw::dds::Participant& p, double velocity_mm_s,
             std::chrono::steady_clock::time_point deadline) {
  using namespace gw::tb::v2;
  auto commands = p.MakeWriter<ManipulatorCommand>();
  auto tracking = p.MakeWriter<TrackingPoints>();
  if (!commands.WaitForMatchedReaders(1, 20s)) return 1;
  std::this_thread::sleep_for(300ms);  // the reader's side of the match
  uint64_t seq = 0;
  auto send = [&](CommandMode mode, float v) {
    ManipulatorCommand c;
    c.seq(++seq);
    c.mode(mode);
    c.source("policy");
    c.translation_mm_s(v);
    commands.Write(c);
    TrackingPoints t;
    t.tip_valid(true);
    tracking.Write(t);
  };
  send(COMMAND_HOME, 0);
  const auto homing_done = std::chrono::steady_clock::now() + 2500ms;
  RunUntilStopped(homing_done, 50ms, [&] {
    TrackingPoints t;
    t.tip_valid(true);
    tracking.Write(t);
  });
  std::cout << "driving" << std::endl;
  RunUntilStopped(deadline, 50ms,
                  [&] { send(COMMAND_VELOCITY, static_cast<float>(velocity_mm_s)); });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("gw-wire-peer", "Test peer for the gwnav wire contract.");
  cli.AddFlag("domain", "N", "DDS domain id", "0");
  cli.AddFlag("transport", "PROFILE", "DDS transport profile", "loopback");
  cli.AddFlag("dds-profiles", "FILE", "QoS profiles file (default: the installed one)");
  cli.AddFlag("name", "NAME", "participant name", "gw-wire-peer");
  cli.AddFlag("seconds", "S", "stop after this long at the latest", "60");
  cli.AddFlag("log-level", "LEVEL", std::string(gw::deploy::kLogLevels), "warn");
  cli.AddSubcommand("echo", "Republishes every sample of the gwnav topics on <topic>/echo.");
  cli.AddSubcommand("discover", "Waits for participants to appear.")
      .AddFlag("expect", "N", "participants to wait for", "1");
  gw::deploy::CommandLine& weights =
      cli.AddSubcommand("weights", "Publishes one PolicyWeights sample.");
  weights.AddFlag("floats", "N", "parameter count", "300000");
  weights.AddFlag("version", "V", "version (also the content seed)", "1");
  cli.AddSubcommand("status", "Publishes ActorStatus instances.")
      .AddFlag("instances", "N", "ActorStatus instances", "30");
  cli.AddSubcommand("drive", "A policy: HOME, then a velocity every 50 ms, with tracking.")
      .AddFlag("mm-s", "V", "translation velocity", "5");
  try {
    if (!cli.Parse(argc, argv)) {
      std::cout << cli.Usage();
      return 0;
    }
    gw::deploy::InitLogging("wire_peer", static_cast<int>(getpid()), cli.Get("log-level"));
    ShutdownSignal::Install();
    const std::string mode = cli.subcommand();
    const gw::deploy::CommandLine& flags = cli.chosen();
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<int64_t>(
                              cli.GetDouble("seconds") * 1000));
    gw::dds::ParticipantOptions options;
    options.domain_id = static_cast<uint32_t>(cli.GetInt("domain", 0, gw::dds::kMaxDomainId));
    options.profile = cli.Get("transport");
    options.name = cli.Get("name");
    options.profiles_file = cli.Get("dds-profiles");
    gw::dds::Participant participant(options);
    if (mode == "echo") return RunEcho(participant, deadline);
    if (mode == "discover") {
      return RunDiscover(participant, static_cast<size_t>(flags.GetInt("expect", 0, 1000)),
                         deadline);
    }
    if (mode == "weights") {
      return RunWeights(participant, static_cast<size_t>(flags.GetInt("floats", 1, 100000000)),
                        static_cast<uint64_t>(flags.GetInt("version", 0, INT64_MAX)), deadline);
    }
    if (mode == "drive") return RunDrive(participant, flags.GetDouble("mm-s"), deadline);
    if (mode == "status") {
      return RunStatus(participant, static_cast<uint32_t>(flags.GetInt("instances", 1, 1000)),
                       deadline);
    }
    throw std::logic_error("mode '" + mode + "' is declared but not handled");
  } catch (const gw::deploy::UsageError& e) {
    std::cerr << "gw-wire-peer: " << e.what() << "\n\n" << cli.Usage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "gw-wire-peer: " << e.what() << "\n";
    return 1;
  }
}
