// ingest_bench: how many transitions per second the learner's ingest path takes from actor
// processes that flood it, the figure a running learner has.
//
// Writers are separate processes, as actors are (this executable again with --role
// chunk-writer): each has its own participant and actor id and writes ready-made 300-step
// liver episodes as one EpisodeChunk each (about 55 KB, as SplitEpisode cuts them at the
// default 60 KB) as fast as reliable delivery lets it. The reading side does what LearnerNode
// does with each chunk: take, EpisodeAssembler::Add (every check), Learner::Ingest
// (normaliser update, replay insert). Each case is measured over a fixed window after a warm-up:
//   --writers LIST   writer process counts (default 1,15)
//   updates off      ingest only: the ingest path's capacity
//   updates on       the shape of LearnerNode's loop: take what waits (up to the reader's
//                    64 chunks), ingest it, then 20 ms of DDPG updates of the default
//                    networks, in one thread, on the same cores as the writers. The rate
//                    limiter is opened (error_buffer 1e15) so that neither side waits for the
//                    other: in a training run samples_per_insert sets the ratio (and
//                    LearnerNode holds at most 8 finished episodes per pass); here the question
//                    is what the path can carry beside the updates.
// Per chunk it reports the reader's time in take, assemble and ingest, and the writers' mean
// time inside write() (serialise, send, and wait while flow control holds it: the writer's 8
// unacknowledged samples, the reader's 64 untaken ones).
// --transport secure --security-dir D (a PKI folder of deploy/pki.sh): the same over DDS
// Security (the writers as the actor role, the reader as the learner).
// Prints one JSON object with one entry per case.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/logging.h"
#include "deploy/runtime/process_config.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/config/config_loader.h"
#include "idl/config/task_fingerprint.h"
#include "idl/dds/participant.h"
#include "learner/learning/learner.h"
#include "learner/wire/episode_chunks.h"
#include "tests/bench/random_episode.h"
#include "tests/support/child_process.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using gw::learner::VectorF;
namespace t = gw::testing;
namespace wire = gw::rl::v2;

constexpr int kEpisodeSteps = 300;
constexpr int kMaxChunkBytes = 60000;  // the actors' default chunk budget
constexpr double kWarmupS = 1.0;
// The "updates on" loop: at most this many chunks taken per pass (the reader's history), then
// this much updating.
constexpr int kChunksPerPass = 64;
constexpr auto kUpdateSlice = 20ms;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct Setup {
  gw::config::LearnerConfig config;
  gw::learner::EpisodeDims dims;
  uint64_t task = 0;
};

Setup DefaultSetup() {
  Setup s;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("learner"), &s.config);
  s.dims = gw::learner::TaskEpisodeDims(s.config.task());
  s.task = gw::config::TaskFingerprint(s.config.task());
  return s;
}

gw::dds::ParticipantOptions Options(int domain, const std::string& transport,
                                    const std::string& security_dir, const std::string& name,
                                    const std::string& role) {
  gw::dds::ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(domain);
  options.profile = transport;
  options.security_dir = security_dir;
  options.name = name;
  options.role = role;
  return options;
}

// ---- the writer child ---------------------------------------------------------------------

// Prints "wrote N write_s W" when done: N chunks written, W seconds spent inside write().
int RunChunkWriter(int domain, const std::string& transport, const std::string& security_dir,
                   int id, double seconds) {
  const Setup s = DefaultSetup();
  gw::dds::Participant participant(Options(domain, transport, security_dir,
                                           "ingest_bench-writer" + std::to_string(id), "actor"));
  auto writer = participant.MakeWriter<wire::EpisodeChunk>();
  if (!writer.WaitForMatchedReaders(1, 30s)) {
    std::cerr << "ingest_bench writer " << id << ": no reader matched in 30 s\n";
    return 1;
  }
  // 16 distinct episodes, renumbered as they go out, so the reader's checks see a real stream.
  std::vector<wire::EpisodeChunk> templates;
  for (int i = 0; i < 16; ++i) {
    uint64_t seq = 0;
    templates.push_back(gw::learner::SplitEpisode(gw::bench::RandomEpisode(s.dims, kEpisodeSteps),
                                                  s.dims, s.task, static_cast<uint32_t>(id), 0,
                                                  &seq, kMaxChunkBytes)
                            .at(0));
  }
  const auto start = Clock::now();
  const auto end = start + std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
  uint64_t seq = 0;
  Clock::duration in_write{};
  uint64_t refused_writes = 0;
  while (Clock::now() < end && !gw::deploy::ShutdownSignal::Requested()) {
    wire::EpisodeChunk c = templates[seq % templates.size()];
    c.chunk_seq(seq);
    c.episode_id(seq);
    const auto before = Clock::now();
    const bool written = writer.Write(c);
    in_write += Clock::now() - before;
    if (written) {
      ++seq;
    } else {
      ++refused_writes;
    }
  }
  std::cout << "wrote " << seq << " write_s " << Seconds(in_write) << " refused " << refused_writes
            << std::endl;
  return 0;
}

// ---- the reading side ---------------------------------------------------------------------

struct CaseFigures {
  int writers = 0;
  bool updates = false;
  double window_s = 0;
  int64_t chunks = 0, transitions = 0, refused = 0, updates_done = 0;
  double take_s = 0, assemble_s = 0, ingest_s = 0, update_s = 0;
  double writer_write_us = 0;         // mean over the writers of time in write() per written chunk
  int64_t writer_refused_writes = 0;  // write() calls that gave up after max_blocking_time
  int writers_reported = 0;
};

struct WriterReport {
  long long written = 0, refused = 0;
  double write_s = 0;
};

// The writer's "wrote N write_s W refused R" line; nullopt if it has none.
std::optional<WriterReport> ParseWriterReport(const std::string& output) {
  WriterReport r;
  const auto at = output.find("wrote ");
  if (at == std::string::npos) return std::nullopt;
  if (std::sscanf(output.c_str() + at, "wrote %lld write_s %lf refused %lld", &r.written,
                  &r.write_s, &r.refused) != 3 ||
      r.written <= 0) {
    return std::nullopt;
  }
  return r;
}

CaseFigures MeasureCase(const Setup& setup, const std::string& self, const std::string& dir,
                        int domain, const std::string& transport, const std::string& security_dir,
                        int writers, bool updates, double window_s) {
  gw::config::LearnerConfig config = setup.config;
  // Neither inserts nor samples ever wait on the limiter (see the header).
  if (updates) config.mutable_rate_limiter()->set_error_buffer(1e15);
  VectorF low, high;
  gw::learner::TaskActionLimits(config.task(), &low, &high);
  gw::learner::Learner learner(config, setup.dims, low, high);
  gw::learner::EpisodeAssembler assembler(setup.dims, config.task().max_episode_steps(),
                                          setup.task);

  gw::dds::Participant participant(
      Options(domain, transport, security_dir, "ingest_bench-reader", "learner"));
  auto reader = participant.MakeReader<wire::EpisodeChunk>();
  std::vector<std::unique_ptr<t::ChildProcess>> children;
  const double writer_s = kWarmupS + window_s + 2.0;
  for (int i = 0; i < writers; ++i) {
    std::vector<std::string> args = {self,
                                     "--role",
                                     "chunk-writer",
                                     "--id",
                                     std::to_string(i),
                                     "--domain",
                                     std::to_string(domain),
                                     "--transport",
                                     transport,
                                     "--seconds",
                                     std::to_string(writer_s)};
    if (!security_dir.empty()) args.insert(args.end(), {"--security-dir", security_dir});
    children.push_back(std::make_unique<t::ChildProcess>(
        args, dir + "/writer_" + std::to_string(writers) + "_" + std::to_string(i) + ".txt"));
  }
  if (!reader.WaitForMatchedWriters(static_cast<size_t>(writers), 60s)) {
    throw std::runtime_error("only " + std::to_string(reader.MatchedWriters()) + " of " +
                             std::to_string(writers) + " writers matched in 60 s");
  }
  reader.WaitForData(30s);

  CaseFigures f;
  f.writers = writers;
  f.updates = updates;
  const auto start =
      Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(kWarmupS * 1000));
  const auto end = start + std::chrono::milliseconds(static_cast<int64_t>(window_s * 1000));
  auto next_progress = start + 1s;
  while (Clock::now() < end) {
    const bool counting = Clock::now() >= start;
    int taken = 0;
    while (taken < kChunksPerPass) {
      const auto t0 = Clock::now();
      auto chunk = reader.TakeNext();
      const auto t1 = Clock::now();
      if (!chunk) break;
      ++taken;
      auto r = assembler.Add(*chunk, learner.counters().policy_version);
      const auto t2 = Clock::now();
      bool ingested = false;
      if (r.episode) {
        // Counts the insert for the (opened) limiter, so that updates may sample.
        if (updates) learner.AdmitInsert(r.episode->transitions(), 0ms);
        ingested = learner.Ingest(*r.episode).empty();
      }
      const auto t3 = Clock::now();
      if (!counting) continue;
      ++f.chunks;
      f.take_s += Seconds(t1 - t0);
      f.assemble_s += Seconds(t2 - t1);
      f.ingest_s += Seconds(t3 - t2);
      if (ingested) {
        f.transitions += r.episode->transitions();
      } else {
        ++f.refused;
      }
    }
    if (updates) {
      const auto u0 = Clock::now();
      const auto slice_end = u0 + kUpdateSlice;
      int64_t done = 0;
      while (Clock::now() < slice_end && learner.Update(0ms)) ++done;
      if (counting) {
        f.updates_done += done;
        f.update_s += Seconds(Clock::now() - u0);
      }
      if (done == 0 && taken == 0) reader.WaitForData(5ms);
    } else if (taken == 0) {
      reader.WaitForData(5ms);
    }
    if (Clock::now() >= next_progress) {
      spdlog::info("  {:.0f} s: {} chunks, {} transitions, {} updates",
                   Seconds(Clock::now() - start), f.chunks, f.transitions, f.updates_done);
      next_progress += 1s;
    }
  }
  f.window_s = Seconds(Clock::now() - start);
  double write_us_sum = 0;
  for (auto& child : children) {
    child->WaitExit(std::chrono::milliseconds(static_cast<int64_t>(writer_s * 1000) + 10000));
    const auto report = ParseWriterReport(child->Output());
    if (!report) continue;
    write_us_sum += 1e6 * report->write_s / static_cast<double>(report->written);
    f.writer_refused_writes += report->refused;
    ++f.writers_reported;
  }
  f.writer_write_us = f.writers_reported > 0 ? write_us_sum / f.writers_reported : -1;
  return f;
}

double PerChunkUs(double total_s, int64_t chunks) {
  return chunks > 0 ? 1e6 * total_s / static_cast<double>(chunks) : 0;
}

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("ingest_bench",
                              "Learner ingest capacity from writer processes over DDS; prints "
                              "one JSON object.");
  cli.AddFlag("seconds", "S", "measuring window per case", "5");
  cli.AddFlag("writers", "N1,N2", "writer process counts to measure", "1,15");
  cli.AddFlag("updates", "off|on|both", "run DDPG updates beside the ingest", "both");
  cli.AddFlag("domain", "N", "DDS domain", "99");
  cli.AddFlag("transport", "PROFILE", "DDS transport profile", "loopback");
  cli.AddFlag("security-dir", "DIR", "PKI folder of deploy/pki.sh (secure profile)");
  cli.AddFlag("role", "ROLE", "(internal) chunk-writer");
  cli.AddFlag("id", "N", "(internal) writer index", "0");
  try {
    if (!cli.Parse(argc, argv)) {
      std::cout << cli.Usage();
      return 0;
    }
    gw::deploy::ShutdownSignal::Install();
    const int domain = static_cast<int>(cli.GetInt("domain", 0, gw::dds::kMaxDomainId));
    const std::string transport = cli.Get("transport");
    const std::string security_dir = cli.Get("security-dir");
    const double seconds = cli.GetDouble("seconds");
    const std::string role = cli.Get("role");
    gw::deploy::InitLogging(role.empty() ? "ingest_bench" : role,
                            static_cast<int>(cli.GetInt("id", 0, 1000)),
                            role.empty() ? "info" : "warn");
    if (role == "chunk-writer") {
      return RunChunkWriter(domain, transport, security_dir,
                            static_cast<int>(cli.GetInt("id", 0, 1000)), seconds);
    }
    if (!role.empty()) throw gw::deploy::UsageError("unknown --role '" + role + "'");
    if (seconds <= 0) throw gw::deploy::UsageError("--seconds must be positive");

    std::vector<int> writer_counts;
    for (const std::string& item : cli.GetList("writers")) {
      const int n = std::atoi(item.c_str());
      if (n < 1 || n > 64 || std::to_string(n) != item) {
        throw gw::deploy::UsageError("--writers expects counts in 1..64, got '" + item + "'");
      }
      writer_counts.push_back(n);
    }
    if (writer_counts.empty()) throw gw::deploy::UsageError("--writers expects N1,N2,...");
    const std::string updates_flag = cli.Get("updates");
    std::vector<bool> update_modes;
    if (updates_flag == "off" || updates_flag == "both") update_modes.push_back(false);
    if (updates_flag == "on" || updates_flag == "both") update_modes.push_back(true);
    if (update_modes.empty()) {
      throw gw::deploy::UsageError("--updates expects off, on or both, got '" + updates_flag + "'");
    }

    const Setup setup = DefaultSetup();
    const std::string self = t::ExecutableDir() + "/ingest_bench";
    const std::string dir = t::MakeTempDir("ingest_bench");
    std::vector<CaseFigures> cases;
    for (const int writers : writer_counts) {
      for (const bool updates : update_modes) {
        spdlog::info(
            "{} writer process(es) -> the learner's ingest path over '{}', updates {} "
            "({} s window)",
            writers, transport, updates ? "on" : "off", seconds);
        cases.push_back(MeasureCase(setup, self, dir, domain, transport, security_dir, writers,
                                    updates, seconds));
        const CaseFigures& f = cases.back();
        spdlog::info("  {:.0f} transitions/s, {:.1f} updates/s, {:.0f} us in write() per chunk",
                     static_cast<double>(f.transitions) / f.window_s,
                     static_cast<double>(f.updates_done) / f.window_s, f.writer_write_us);
      }
    }
    std::filesystem::remove_all(dir);

    std::ostringstream json;
    json.setf(std::ios::fixed);
    json.precision(1);
    json << "{\"transport\": \"" << transport << "\", \"chunk_steps\": " << kEpisodeSteps
         << ", \"cases\": [";
    for (size_t i = 0; i < cases.size(); ++i) {
      const CaseFigures& f = cases[i];
      json << (i ? ",\n  " : "\n  ") << "{\"writers\": " << f.writers
           << ", \"updates\": " << (f.updates ? "true" : "false") << ", \"seconds\": " << f.window_s
           << ", \"chunks_per_s\": " << static_cast<double>(f.chunks) / f.window_s
           << ", \"transitions_per_s\": " << static_cast<double>(f.transitions) / f.window_s
           << ", \"updates_per_s\": " << static_cast<double>(f.updates_done) / f.window_s
           << ", \"refused\": " << f.refused
           << ", \"take_us_per_chunk\": " << PerChunkUs(f.take_s, f.chunks)
           << ", \"assemble_us_per_chunk\": " << PerChunkUs(f.assemble_s, f.chunks)
           << ", \"ingest_us_per_chunk\": " << PerChunkUs(f.ingest_s, f.chunks)
           << ", \"update_share\": " << (f.window_s > 0 ? f.update_s / f.window_s : 0)
           << ", \"writer_write_us_per_chunk\": " << f.writer_write_us
           << ", \"writer_refused_writes\": " << f.writer_refused_writes
           << ", \"writers_reported\": " << f.writers_reported << "}";
    }
    json << "]}\n";
    std::cout << json.str();
    return 0;
  } catch (const gw::deploy::UsageError& e) {
    std::cerr << "ingest_bench: " << e.what() << "\n\n" << cli.Usage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ingest_bench: " << e.what() << "\n";
    return 1;
  }
}
