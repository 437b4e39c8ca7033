// Writes the seed inputs of the fuzz targets that take binary samples, into the corpus folders
// under argv[1] (tests/fuzz/corpus): well-formed samples a fuzzer starts from, so its mutations
// begin past the deserialiser. Run again when a wire type changes:
//   build/bin/fuzz_seeds tests/fuzz/corpus
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "deploy/runtime/process_config.h"
#include "gw_rlPubSubTypes.h"
#include "gw_tbPubSubTypes.h"
#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"
#include "idl/config/task_fingerprint.h"
#include "learner/learning/learner.h"
#include "learner/wire/episode_chunks.h"
#include "learner/wire/policy_weights.h"
#include "manipulator_agent/protocol/frame_codec.h"
#include "manipulator_agent/protocol/messages.h"
#include "sim_core/anatomy/vessel_file.h"
#include "tests/bench/random_episode.h"
#include "tests/fuzz/wire_sample.h"

namespace {

namespace fs = std::filesystem;
namespace p = gw::manipulator::protocol;

void Write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
  std::printf("%s (%zu bytes)\n", path.c_str(), bytes.size());
}

std::string U16(size_t n) { return {static_cast<char>(n & 0xff), static_cast<char>(n >> 8)}; }

std::string Bytes(const std::vector<uint8_t>& v) { return std::string(v.begin(), v.end()); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path root(argv[1]);
  gw::config::LearnerConfig defaults;
  gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("learner"), &defaults);
  const auto& task = defaults.task();
  const gw::learner::EpisodeDims dims = gw::learner::TaskEpisodeDims(task);
  const uint64_t fingerprint = gw::config::TaskFingerprint(task);

  // Two episodes of one actor, the second cut into three chunks: [flags][length][CDR] records.
  std::srand(1);
  uint64_t next_seq = 0;
  std::string stream;
  gw::learner::EpisodeAssembler check(dims, task.max_episode_steps(), fingerprint);
  int assembled = 0;
  for (const auto& [episode_id, steps, budget] :
       {std::tuple{1, 4, 60000}, std::tuple{2, 12, 2000}}) {
    gw::learner::Episode e = gw::bench::RandomEpisode(dims, steps);
    for (const auto& chunk : gw::learner::SplitEpisode(
             e, dims, fingerprint, 0, static_cast<uint64_t>(episode_id), &next_seq, budget)) {
      const std::string cdr = gw::fuzz::Serialize<gw::rl::v2::EpisodeChunkPubSubType>(chunk);
      stream += std::string(1, '\0') + U16(cdr.size()) + cdr;
      const auto result = check.Add(chunk, 0);
      if (!result.error.empty())
        std::fprintf(stderr, "seed chunk refused: %s\n", result.error.c_str());
      assembled += result.episode.has_value();
    }
  }
  if (assembled != 2) {
    std::fprintf(stderr, "the episode seeds do not assemble (%d of 2)\n", assembled);
    return 1;
  }
  Write(root / "episode_chunk" / "two_episodes", stream);

  // Weights of a small network, CRC intact (flags 0).
  gw::learner::PolicySnapshot s;
  s.version = 3;
  s.actor_shape = {
      dims.observation + dims.goal_input, {8}, dims.action, gw::learner::OutputActivation::kTanh};
  s.actor_parameters = gw::learner::VectorF::Random(s.actor_shape.ParameterCount());
  s.observation_mean = gw::learner::VectorF::Zero(dims.observation);
  s.observation_std = gw::learner::VectorF::Ones(dims.observation);
  s.goal_mean = gw::learner::VectorF::Zero(dims.goal_input);
  s.goal_std = gw::learner::VectorF::Ones(dims.goal_input);
  s.action_low = -gw::learner::VectorF::Ones(dims.action);
  s.action_high = gw::learner::VectorF::Ones(dims.action);
  Write(root / "policy_weights" / "small_network",
        std::string(1, '\0') + gw::fuzz::Serialize<gw::rl::v2::PolicyWeightsPubSubType>(
                                   gw::learner::ToPolicyWeights(s)));

  // A 16 x 16 mono8 and a 32 x 16 mono16 frame (the smallest the tracker takes is 16 x 16).
  gw::tb::v2::FluoroFrame frame;
  frame.width(16);
  frame.height(16);
  frame.format(gw::tb::v2::PIXEL_MONO8);
  frame.pixels(std::vector<uint8_t>(16 * 16, 128));
  Write(root / "fluoro_frame" / "mono8",
        gw::fuzz::Serialize<gw::tb::v2::FluoroFramePubSubType>(frame));
  frame.width(32);
  frame.height(16);
  frame.format(gw::tb::v2::PIXEL_MONO16);
  frame.pixels(std::vector<uint8_t>(32 * 16 * 2, 7));
  Write(root / "fluoro_frame" / "mono16",
        gw::fuzz::Serialize<gw::tb::v2::FluoroFramePubSubType>(frame));

  // A host's session: HELLO, HOME, a velocity, STOP, each 10 ms apart ([dt][length][bytes]).
  std::string session;
  uint16_t seq = 0;
  for (const p::Frame& f :
       {p::MakeHello(++seq), p::MakeFrame(p::MessageType::kHome, ++seq),
        p::MakeVelocity(++seq, p::VelocityPayload{}), p::MakeFrame(p::MessageType::kStop, ++seq)}) {
    const std::string bytes = Bytes(p::EncodeFrame(f));
    session += std::string(1, 10) + std::string(1, static_cast<char>(bytes.size())) + bytes;
  }
  Write(root / "device_protocol" / "session", session);

  Write(root / "vessel_json" / "porcine_liver_v2",
        gw::sim::VesselToJson(gw::sim::LoadVesselSpec("porcine_liver_v2")));
  Write(root / "action_csv" / "push_and_turn",
        "rotation_rad_s,translation_mm_s\n0,5\n0.5,2.5\n\n-6.28, -10\n");
  Write(root / "config" / "dds_block", "dds { domain_id: 3 transport_profile: \"loopback\" }\n");
  return 0;
}
