// Every wire type as named, readable fields: what `gw-monitor echo` prints and --field selects.
//
// A field is (name, text). Scalars are printed in full (floats with 6 significant digits, enums
// by name). Big payloads are summarised, never dumped: a sequence as "[N floats]", a
// PolicyWeights' parameters as their count, bytes, CRC-32 and whether the CRC matches (so a
// monitor shows a damaged sample as damaged), a FluoroFrame's pixels as their byte count. Names
// are the IDL's, with nested structs joined by '.' (observation_normalizer.clip).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gw_rl.h"
#include "gw_tb.h"

namespace gw::monitor {

using Fields = std::vector<std::pair<std::string, std::string>>;

Fields FieldsOf(const gw::rl::v2::EpisodeChunk& sample);
Fields FieldsOf(const gw::rl::v2::PolicyWeights& sample);
Fields FieldsOf(const gw::rl::v2::ActorStatus& sample);
Fields FieldsOf(const gw::rl::v2::ActorControl& sample);
Fields FieldsOf(const gw::rl::v2::EvalResult& sample);
Fields FieldsOf(const gw::rl::v2::TrainingStats& sample);
Fields FieldsOf(const gw::rl::v2::IngestGate& sample);
Fields FieldsOf(const gw::tb::v2::FluoroFrame& sample);
Fields FieldsOf(const gw::tb::v2::TrackingPoints& sample);
Fields FieldsOf(const gw::tb::v2::ManipulatorCommand& sample);
Fields FieldsOf(const gw::tb::v2::ManipulatorState& sample);

// Enum names as the IDL spells them without their prefix ("SUCCESS", "TRAINING", "MONO8").
const char* OutcomeName(gw::rl::v2::EpisodeOutcome outcome);
const char* ActorStateName(gw::rl::v2::ActorState state);

// A float as printed in fields: 6 significant digits, "nan" and "inf" spelled out.
std::string FormatNumber(double value);

}  // namespace gw::monitor
