// Fuzz target: the learner's checks of EpisodeChunks from serialised bytes (the CDR a reader
// gets), through EpisodeAssembler over a stream of chunks. The input is a sequence of records
// [flags u8][length u16][CDR bytes]; flags bit 0 sets the learner's task fingerprint (so the
// checks behind the fingerprint are reached), bit 1 the actor id 0. Whatever arrives, a refused
// chunk names why, and an episode that comes out is whole: the task's widths, one more
// observation than actions, finite values, actions in [-1, 1].
#include <cstddef>
#include <cstdint>

#include "deploy/runtime/process_config.h"
#include "gw_rlPubSubTypes.h"
#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"
#include "idl/config/task_fingerprint.h"
#include "learner/learning/learner.h"
#include "learner/wire/episode_chunks.h"
#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/wire_sample.h"

namespace {

struct Task {
  Task() {
    gw::config::LearnerConfig defaults;  // the default learner's task
    gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("learner"), &defaults);
    config.CopyFrom(defaults.task());
    dims = gw::learner::TaskEpisodeDims(config);
    fingerprint = gw::config::TaskFingerprint(config);
  }
  gw::config::TaskConfig config;
  gw::learner::EpisodeDims dims;
  uint64_t fingerprint = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const Task task;
  gw::learner::EpisodeAssembler assembler(task.dims, 300, task.fingerprint);
  gw::fuzz::FuzzInput input(data, size);
  while (input.remaining() > 0) {
    const uint8_t flags = input.Byte();
    const uint16_t length = input.U16();
    gw::rl::v2::EpisodeChunk chunk;
    if (!gw::fuzz::Deserialize<gw::rl::v2::EpisodeChunkPubSubType>(input.Take(length), &chunk)) {
      continue;
    }
    if (flags & 1) chunk.task_fingerprint(task.fingerprint);
    if (flags & 2) chunk.actor_id(0);
    const auto result = assembler.Add(chunk, 1000);
    if (!result.episode) continue;
    if (!result.error.empty()) __builtin_trap();  // an episode from a refused chunk
    const gw::learner::Episode& e = *result.episode;
    if (!gw::learner::CheckEpisode(e, task.dims).empty()) __builtin_trap();
  }
  return 0;
}
