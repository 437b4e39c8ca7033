// wire_bench: throughput and latency of the wire contract on this machine, as one JSON object.
//
//  - EpisodeChunk throughput: --writers processes (default 15, the actor count) each stream
//    300-step chunks (about 49 KB, a full episode of the paper's task) as fast as reliable
//    delivery allows to one reader (the learner), over each transport profile. Counted at the
//    reader over a fixed window after a warm-up.
//  - PolicyWeights latency: one writer (the learner) publishes --weights-count versions of
//    --weights-floats parameters (default 150,000 = 0.6 MB) at 10 Hz to --readers processes;
//    latency = reader's receive time - writer's source timestamp (same host, same clock).
//    Reported per delivery (p50, p99) and per version until the last reader had it.
//  - With --security-dir D (a PKI folder of deploy/pki.sh) the same over the "secure" profile
//    (DDS Security: signed chunks and weights), for the cost of security beside loopback.
//  - --transports picks the profiles (default loopback,local). Across machines:
//    --transports multihost --child-netns NS1,NS2 runs the children in those network
//    namespaces (child i in NS[i mod n], through `ip netns exec`), the peers from
//    $GWNAV_DDS_PEERS; tests/bench/multihost_bench.sh builds the namespaces and runs it so.
// Child processes are this executable again with --role; all are ended by recorded pid.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/dds/participant.h"
#include "idl/dds/policy_weights_crc.h"
#include "tests/support/child_process.h"
#include "tests/support/wire_samples.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace t = gw::testing;

constexpr uint32_t kChunkSteps = 300;

// The PKI folder of the secure profile (--security-dir), empty without it.
std::string g_security_dir;
// Network namespaces the children run in (--child-netns), empty: this one.
std::vector<std::string> g_child_netns;

// `role` is the DDS Security role the participant presents on the secure profile.
gw::dds::ParticipantOptions Options(int domain, const std::string& transport,
                                    const std::string& name, const std::string& role) {
  gw::dds::ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(domain);
  options.profile = transport;
  options.name = name;
  if (transport == "secure") {
    options.security_dir = g_security_dir;
    options.role = role;
  }
  return options;
}

int64_t NowRealtimeNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return -1;
  std::sort(values.begin(), values.end());
  const size_t index = static_cast<size_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(index, values.size() - 1)];
}

// ---- child roles --------------------------------------------------------------------------

int RunChunkWriter(int domain, const std::string& transport, int id, double seconds) {
  gw::dds::Participant participant(
      Options(domain, transport, "chunk_writer" + std::to_string(id), "actor"));
  auto writer = participant.MakeWriter<gw::rl::v2::EpisodeChunk>();
  if (!writer.WaitForMatchedReaders(1, 30s)) return 1;
  auto chunk = t::MakeEpisodeChunk(static_cast<uint64_t>(id), kChunkSteps);
  chunk.actor_id(static_cast<uint32_t>(id));
  const auto end = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
  uint64_t seq = 0;
  while (Clock::now() < end && !gw::deploy::ShutdownSignal::Requested()) {
    chunk.chunk_seq(seq);
    if (writer.Write(chunk)) ++seq;
  }
  writer.WaitForAcknowledgments(2s);
  std::cout << "wrote " << seq << std::endl;
  return 0;
}

int RunWeightsReader(int domain, const std::string& transport, int id, int count) {
  gw::dds::Participant participant(
      Options(domain, transport, "weights_reader" + std::to_string(id), "actor"));
  auto reader = participant.MakeReader<gw::rl::v2::PolicyWeights>();
  std::cout << "ready" << std::endl;
  const auto give_up = Clock::now() + 60s;
  int received = 0;
  while (received < count && Clock::now() < give_up && !gw::deploy::ShutdownSignal::Requested()) {
    if (!reader.WaitForData(200ms)) continue;
    gw::rl::v2::PolicyWeights weights;
    int64_t source_ns = 0;
    while (auto sample = reader.TakeNext(&source_ns)) {
      const int64_t now_ns = NowRealtimeNs();
      const bool intact = gw::dds::PolicyWeightsCrc(*sample) == sample->crc32();
      std::cout << "lat " << sample->version() << " " << (now_ns - source_ns) << " "
                << (intact ? 1 : 0) << "\n";
      ++received;
      if (sample->version() + 1 >= static_cast<uint64_t>(count)) received = count;
    }
  }
  std::cout << "done" << std::endl;
  return 0;
}

// ---- measurements -------------------------------------------------------------------------

struct ChunkFigures {
  double chunks_per_s = 0;
  double mb_per_s = 0;
  size_t chunk_bytes = 0;
};

std::vector<std::string> ChildBase(const std::string& self, int domain, const std::string& t,
                                   int index) {
  std::vector<std::string> args;
  if (!g_child_netns.empty()) {
    const auto& netns = g_child_netns[static_cast<size_t>(index) % g_child_netns.size()];
    args = {"/bin/ip", "netns", "exec", netns};
  }
  args.insert(args.end(), {self, "--domain", std::to_string(domain), "--transport", t});
  if (!g_security_dir.empty()) args.insert(args.end(), {"--security-dir", g_security_dir});
  return args;
}

ChunkFigures MeasureChunks(const std::string& self, const std::string& dir, int domain,
                           const std::string& transport, int writers, double window_s) {
  gw::dds::Participant participant(Options(domain, transport, "chunk_reader", "learner"));
  auto reader = participant.MakeReader<gw::rl::v2::EpisodeChunk>();
  const double warmup_s = 1.0;
  std::vector<std::unique_ptr<t::ChildProcess>> children;
  for (int i = 0; i < writers; ++i) {
    auto args = ChildBase(self, domain, transport, i);
    args.insert(args.end(), {"--role", "chunk-writer", "--id", std::to_string(i), "--seconds",
                             std::to_string(warmup_s + window_s + 1.5)});
    children.push_back(std::make_unique<t::ChildProcess>(
        args, dir + "/chunk_writer_" + transport + std::to_string(i) + ".txt"));
  }
  if (!reader.WaitForMatchedWriters(writers, 60s)) {
    spdlog::error("only {} of {} chunk writers matched", reader.MatchedWriters(), writers);
  }
  // Wait for the first chunk, skip the warm-up, then count a fixed window.
  reader.WaitForData(30s);
  std::vector<gw::rl::v2::EpisodeChunk> batch;
  const auto start =
      Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(warmup_s * 1000));
  const auto end = start + std::chrono::milliseconds(static_cast<int64_t>(window_s * 1000));
  size_t chunks = 0, bytes = 0, chunk_bytes = 0;
  while (Clock::now() < end) {
    reader.WaitForData(50ms);
    batch.clear();
    reader.TakeAvailable(batch);
    if (Clock::now() < start) continue;
    for (const auto& c : batch) {
      chunk_bytes = (c.observation().size() + c.achieved_goal().size() + c.action().size() +
                     c.desired_goal().size() + c.final_observation().size() +
                     c.final_achieved_goal().size()) * sizeof(float) + 64;
      ++chunks;
      bytes += chunk_bytes;
    }
  }
  for (auto& child : children) child->WaitExit(10s);
  ChunkFigures figures;
  figures.chunks_per_s = static_cast<double>(chunks) / window_s;
  figures.mb_per_s = static_cast<double>(bytes) / window_s / 1e6;
  figures.chunk_bytes = chunk_bytes;
  return figures;
}

struct WeightsFigures {
  double p50_ms = -1, p99_ms = -1, all_p50_ms = -1, all_p99_ms = -1, max_ms = -1;
  double delivered_fraction = 0;
  bool all_intact = true;
};

WeightsFigures MeasureWeights(const std::string& self, const std::string& dir, int domain,
                              const std::string& transport, int readers, int count,
                              size_t floats) {
  gw::dds::Participant participant(Options(domain, transport, "weights_writer", "learner"));
  auto writer = participant.MakeWriter<gw::rl::v2::PolicyWeights>();
  std::vector<std::unique_ptr<t::ChildProcess>> children;
  for (int i = 0; i < readers; ++i) {
    auto args = ChildBase(self, domain, transport, i);
    args.insert(args.end(), {"--role", "weights-reader", "--id", std::to_string(i),
                             "--weights-count", std::to_string(count)});
    children.push_back(std::make_unique<t::ChildProcess>(
        args, dir + "/weights_reader_" + transport + std::to_string(i) + ".txt"));
  }
  if (!writer.WaitForMatchedReaders(readers, 60s)) {
    spdlog::error("only {} of {} weights readers matched", writer.MatchedReaders(), readers);
  }
  std::this_thread::sleep_for(500ms);  // let every reader's discovery settle
  auto weights = t::MakePolicyWeights(0, floats);
  for (int version = 0; version < count; ++version) {
    weights.version(static_cast<uint64_t>(version));
    weights.parameters()[0] = static_cast<float>(version);
    weights.crc32(gw::dds::PolicyWeightsCrc(weights));
    const auto next = Clock::now() + 100ms;
    writer.Write(weights);
    std::this_thread::sleep_until(next);
  }
  for (auto& child : children) child->WaitExit(30s);

  std::vector<double> latencies_ms;
  std::map<uint64_t, std::vector<double>> by_version;
  WeightsFigures figures;
  for (auto& child : children) {
    std::istringstream lines(child->Output());
    std::string tag;
    while (lines >> tag) {
      if (tag != "lat") continue;
      uint64_t version = 0;
      int64_t ns = 0;
      int intact = 0;
      lines >> version >> ns >> intact;
      figures.all_intact = figures.all_intact && intact == 1;
      latencies_ms.push_back(static_cast<double>(ns) / 1e6);
      by_version[version].push_back(static_cast<double>(ns) / 1e6);
    }
  }
  std::vector<double> all_readers_ms;
  for (const auto& [version, values] : by_version) {
    if (static_cast<int>(values.size()) == readers) {
      all_readers_ms.push_back(*std::max_element(values.begin(), values.end()));
    }
  }
  figures.p50_ms = Percentile(latencies_ms, 0.50);
  figures.p99_ms = Percentile(latencies_ms, 0.99);
  figures.max_ms = latencies_ms.empty() ? -1 : *std::max_element(latencies_ms.begin(),
                                                                   latencies_ms.end());
  figures.all_p50_ms = Percentile(all_readers_ms, 0.50);
  figures.all_p99_ms = Percentile(all_readers_ms, 0.99);
  figures.delivered_fraction =
      static_cast<double>(latencies_ms.size()) / static_cast<double>(readers * count);
  return figures;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("wire_bench",
                              "Measures EpisodeChunk throughput and PolicyWeights latency; "
                              "prints one JSON object.");
  cli.AddFlag("domain", "N", "DDS domain id", "77");
  cli.AddFlag("writers", "N", "EpisodeChunk writer processes", "15");
  cli.AddFlag("readers", "N", "PolicyWeights reader processes", "15");
  cli.AddFlag("seconds", "S", "EpisodeChunk measuring window per transport", "4");
  cli.AddFlag("weights-floats", "N", "PolicyWeights parameter count", "150000");
  cli.AddFlag("weights-count", "N", "PolicyWeights versions published", "40");
  cli.AddFlag("transport", "PROFILE", "(child roles) transport profile", "loopback");
  cli.AddFlag("security-dir", "DIR", "PKI folder of deploy/pki.sh: measure the secure profile too");
  cli.AddFlag("transports", "A,B", "transport profiles to measure", "loopback,local");
  cli.AddFlag("child-netns", "NS1,NS2",
              "run child i in network namespace NS[i mod n] (multihost measurements)");
  cli.AddFlag("role", "ROLE", "(internal) chunk-writer | weights-reader");
  cli.AddFlag("id", "N", "(internal) child index", "0");
  cli.AddFlag("log-level", "LEVEL", std::string(gw::deploy::kLogLevels), "info");
  try {
    if (!cli.Parse(argc, argv)) {
      std::cout << cli.Usage();
      return 0;
    }
    gw::deploy::ShutdownSignal::Install();
    const int domain = static_cast<int>(cli.GetInt("domain", 0, gw::dds::kMaxDomainId));
    const std::string role = cli.Get("role");
    g_security_dir = cli.Get("security-dir");
    gw::deploy::InitLogging(role.empty() ? "wire_bench" : role,
                            static_cast<int>(cli.GetInt("id", 0, 1000)),
                            role.empty() ? cli.Get("log-level") : "warn");
    if (role == "chunk-writer") {
      return RunChunkWriter(domain, cli.Get("transport"),
                            static_cast<int>(cli.GetInt("id", 0, 1000)), cli.GetDouble("seconds"));
    }
    if (role == "weights-reader") {
      return RunWeightsReader(domain, cli.Get("transport"),
                              static_cast<int>(cli.GetInt("id", 0, 1000)),
                              static_cast<int>(cli.GetInt("weights-count", 1, 100000)));
    }
    if (!role.empty()) throw gw::deploy::UsageError("unknown --role '" + role + "'");

    const std::string self = t::ExecutableDir() + "/wire_bench";
    const std::string dir = t::MakeTempDir("wire_bench");
    const int writers = static_cast<int>(cli.GetInt("writers", 1, 64));
    const int readers = static_cast<int>(cli.GetInt("readers", 1, 64));
    const int count = static_cast<int>(cli.GetInt("weights-count", 1, 100000));
    const size_t floats = static_cast<size_t>(cli.GetInt("weights-floats", 1, 100000000));
    const double window_s = cli.GetDouble("seconds");

    std::map<std::string, ChunkFigures> chunks;
    std::map<std::string, WeightsFigures> weights;
    std::vector<std::string> transports = cli.GetList("transports");
    if (transports.empty()) throw gw::deploy::UsageError("--transports expects A,B,...");
    g_child_netns = cli.GetList("child-netns");
    if (!g_security_dir.empty()) transports.push_back("secure");
    for (const std::string& transport : transports) {
      spdlog::info("EpisodeChunk: {} writers -> 1 reader over '{}' ({} s window)", writers,
                   transport, window_s);
      chunks[transport] = MeasureChunks(self, dir, domain, transport, writers, window_s);
      spdlog::info("  {:.0f} chunks/s, {:.1f} MB/s", chunks[transport].chunks_per_s,
                   chunks[transport].mb_per_s);
      spdlog::info("PolicyWeights: {} x {:.1f} MB -> {} readers over '{}'", count,
                   static_cast<double>(floats) * 4 / 1e6, readers, transport);
      weights[transport] = MeasureWeights(self, dir, domain, transport, readers, count, floats);
      spdlog::info("  p50 {:.2f} ms, p99 {:.2f} ms, delivered {:.3f}", weights[transport].p50_ms,
                   weights[transport].p99_ms, weights[transport].delivered_fraction);
    }
    std::filesystem::remove_all(dir);

    std::ostringstream json;
    json.setf(std::ios::fixed);
    json.precision(3);
    const auto& lb = chunks[transports.front()];
    const auto& wl = weights[transports.front()];
    json << "{\"writers\": " << writers << ", \"readers\": " << readers
         << ", \"chunk_bytes\": " << lb.chunk_bytes << ", \"weights_bytes\": " << floats * 4
         << ",\n \"chunks_per_s\": " << lb.chunks_per_s << ", \"chunk_mb_per_s\": " << lb.mb_per_s
         << ", \"weights_p50_ms\": " << wl.p50_ms << ", \"weights_p99_ms\": " << wl.p99_ms;
    for (const auto& [transport, c] : chunks) {
      const auto& w = weights[transport];
      json << ",\n \"" << transport << "\": {\"chunks_per_s\": " << c.chunks_per_s
           << ", \"chunk_mb_per_s\": " << c.mb_per_s << ", \"weights_p50_ms\": " << w.p50_ms
           << ", \"weights_p99_ms\": " << w.p99_ms << ", \"weights_max_ms\": " << w.max_ms
           << ", \"weights_all_readers_p50_ms\": " << w.all_p50_ms
           << ", \"weights_all_readers_p99_ms\": " << w.all_p99_ms
           << ", \"weights_delivered_fraction\": " << w.delivered_fraction
           << ", \"weights_all_intact\": " << (w.all_intact ? "true" : "false") << "}";
    }
    json << "}\n";
    std::cout << json.str();
    return 0;
  } catch (const gw::deploy::UsageError& e) {
    std::cerr << "wire_bench: " << e.what() << "\n\n" << cli.Usage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "wire_bench: " << e.what() << "\n";
    return 1;
  }
}
