// ingest_bench: how many transitions per second the learner's ingest path takes when a
// synthetic writer floods it: a writer thread (its own participant, loopback UDP as the
// actors use) writes ready-made 300-step liver episodes as EpisodeChunks (one chunk each, as
// SplitEpisode cuts them at the default 60 KB) as fast as DDS lets it; the reading side does
// what LearnerNode does with each: take, EpisodeAssembler::Add (every check), Learner::Ingest
// (normaliser update, replay insert). No DDPG updates run: this is the ingest capacity.
// Prints one JSON object: chunks_per_s, transitions_per_s, refused, and the seconds measured.
// --transport secure --security-dir D (a PKI folder of deploy/pki.sh): the same over DDS
// Security (the writer as the actor role, the reader as the learner), for security's cost.
// Usage: ingest_bench [--seconds S] [--domain N] [--transport PROFILE] [--security-dir D]
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "deploy/runtime/command_line.h"
#include "deploy/runtime/process_config.h"
#include "idl/config/config_loader.h"
#include "idl/config/task_fingerprint.h"
#include "idl/dds/participant.h"
#include "learner/learning/learner.h"
#include "learner/wire/episode_chunks.h"
#include "tests/bench/random_episode.h"

namespace {

using Clock = std::chrono::steady_clock;
using gw::learner::VectorF;
namespace wire = gw::rl::v2;

}  // namespace

int main(int argc, char** argv) {
  gw::deploy::CommandLine cli("ingest_bench", "Learner ingest capacity over loopback DDS.");
  cli.AddFlag("seconds", "S", "measurement time", "10");
  cli.AddFlag("domain", "N", "DDS domain", "99");
  cli.AddFlag("transport", "PROFILE", "DDS transport profile", "loopback");
  cli.AddFlag("security-dir", "DIR", "PKI folder of deploy/pki.sh (secure profile)");
  try {
    if (!cli.Parse(argc, argv)) {
      std::cout << cli.Usage();
      return 0;
    }
    const double seconds = cli.GetDouble("seconds");
    gw::config::LearnerConfig config;
    gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("learner"), &config);
    const gw::learner::EpisodeDims dims = gw::learner::TaskEpisodeDims(config.task());
    VectorF low, high;
    gw::learner::TaskActionLimits(config.task(), &low, &high);
    gw::learner::Learner learner(config, dims, low, high);
    const uint64_t task = gw::config::TaskFingerprint(config.task());
    gw::learner::EpisodeAssembler assembler(dims, config.task().max_episode_steps(), task);

    gw::dds::ParticipantOptions options;
    options.domain_id = static_cast<uint32_t>(cli.GetInt("domain", 0, 232));
    options.profile = cli.Get("transport");
    options.security_dir = cli.Get("security-dir");
    options.name = "ingest_bench-reader";
    options.role = "learner";
    gw::dds::Participant reader_side(options);
    options.name = "ingest_bench-writer";
    options.role = "actor";
    gw::dds::Participant writer_side(options);
    auto reader = reader_side.MakeReader<wire::EpisodeChunk>();
    auto writer = writer_side.MakeWriter<wire::EpisodeChunk>();
    // Both sides: the writer's first match may be another reader on the domain (a monitor), and
    // a writer that floods before our reader matched starves the match itself (the reader never
    // received a chunk with two monitors attached).
    if (!writer.WaitForMatchedReaders(1, std::chrono::seconds(10)) ||
        !reader.WaitForMatchedWriters(1, std::chrono::seconds(10))) {
      std::cerr << "ingest_bench: the reader did not match\n";
      return 1;
    }
    // 16 distinct episodes, renumbered as they go out.
    std::vector<wire::EpisodeChunk> templates;
    for (int i = 0; i < 16; ++i) {
      uint64_t seq = 0;
      templates.push_back(gw::learner::SplitEpisode(gw::bench::RandomEpisode(dims, 300), dims, task,
                                                    0, 0, &seq, 60000)[0]);
    }
    std::atomic<bool> stop{false};
    std::thread flood([&] {
      uint64_t seq = 0;
      while (!stop) {
        wire::EpisodeChunk c = templates[seq % templates.size()];
        c.chunk_seq(seq);
        c.episode_id(seq);
        if (writer.Write(c)) ++seq;
      }
    });
    int64_t chunks = 0, transitions = 0, refused = 0;
    const auto start = Clock::now();
    int64_t progress_at = 1;
    while (std::chrono::duration<double>(Clock::now() - start).count() < seconds) {
      auto chunk = reader.TakeNext();
      if (!chunk) {
        reader.WaitForData(std::chrono::milliseconds(5));
        continue;
      }
      ++chunks;
      auto r = assembler.Add(*chunk, 0);
      if (!r.episode) {
        ++refused;
        continue;
      }
      if (!learner.Ingest(*r.episode).empty()) ++refused;
      transitions += r.episode->transitions();
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      if (elapsed >= progress_at) {
        std::cerr << "[ingest_bench] " << progress_at << " s: " << transitions << " transitions\n";
        ++progress_at;
      }
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    stop = true;
    flood.join();
    std::printf(
        "{\"transport\": \"%s\", \"seconds\": %.1f, \"chunks_per_s\": %.1f, "
        "\"transitions_per_s\": %.0f, \"refused\": %lld, \"chunk_steps\": 300}\n",
        options.profile.c_str(), elapsed, chunks / elapsed, transitions / elapsed,
        static_cast<long long>(refused));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ingest_bench: " << e.what() << "\n";
    return 1;
  }
}
