// The task's fingerprint: a 64-bit hash of a TaskConfig (FNV-1a over its deterministic binary
// serialisation), so the learner and every actor can prove they run the same task. It travels
// in EpisodeChunk, PolicyWeights and ActorStatus (gw_rl.idl); a chunk of another task is refused
// (learner/wire/episode_chunks.h), and TaskDifferences names the fields that differ, from the
// task text an actor's ActorStatus carries.
//
// Two configs have the same fingerprint exactly when their field values are equal (up to
// 64-bit collisions); a field left at its default and one set to the default are the same
// (proto3 does not tell them apart either).
#pragma once

#include <cstdint>
#include <string>

#include "idl/config/task.pb.h"

namespace gw::config {

uint64_t TaskFingerprint(const TaskConfig& task);
// As logs show it: 16 hex digits.
std::string TaskFingerprintText(uint64_t fingerprint);

// The fields in which `theirs` differs from `ours`, one "field: ours -> theirs" each, joined by
// "; " (empty if equal). Nested fields are named by path, e.g. "observe.depth: false -> true".
std::string TaskDifferences(const TaskConfig& ours, const TaskConfig& theirs);

}  // namespace gw::config
