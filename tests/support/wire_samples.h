// Deterministic samples of every wire type, with every field set from a seed, so a round trip
// through DDS can be checked field by field (operator== of the generated types).
#pragma once

#include <cstddef>
#include <cstdint>

#include "gw_rl.h"
#include "gw_tb.h"

namespace gw::testing {

gw::rl::v2::EpisodeChunk MakeEpisodeChunk(uint64_t seed, uint32_t steps = 12);
// parameter_count floats, crc32 set.
gw::rl::v2::PolicyWeights MakePolicyWeights(uint64_t seed, size_t parameter_count = 1000);
gw::rl::v2::ActorStatus MakeActorStatus(uint64_t seed, uint32_t actor_id);
gw::rl::v2::ActorControl MakeActorControl(uint64_t seed);
gw::rl::v2::EvalResult MakeEvalResult(uint64_t seed);
gw::rl::v2::TrainingStats MakeTrainingStats(uint64_t seed);
gw::rl::v2::IngestGate MakeIngestGate(uint64_t seed);
gw::tb::v2::FluoroFrame MakeFluoroFrame(uint64_t seed, uint16_t width = 64, uint16_t height = 48);
gw::tb::v2::TrackingPoints MakeTrackingPoints(uint64_t seed);
gw::tb::v2::ManipulatorCommand MakeManipulatorCommand(uint64_t seed);
gw::tb::v2::ManipulatorState MakeManipulatorState(uint64_t seed);

}  // namespace gw::testing
