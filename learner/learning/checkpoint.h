// Learner checkpoints: both networks and their targets, Adam moments, normaliser statistics,
// the replay contents, counters and the RNG state, in one protobuf (checkpoint.proto).
//
// File layout: "GWCK" magic, u32 format version, u64 payload bytes, u32 CRC-32 of the payload,
// then the serialised Checkpoint. Written atomically: a temporary file in the same folder,
// fsync, rename, fsync of the folder, so a crash leaves the old checkpoint or the new one,
// never half of one. A file that is truncated, corrupt (CRC), of another format or of another
// task's dimensions is refused with CheckpointError saying which.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "learner/learning/checkpoint.pb.h"
#include "learner/learning/learner.h"

namespace gw::learner {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Captures the learner (with its replay if include_replay) and the driver's progress.
checkpoint::Checkpoint CaptureCheckpoint(Learner& learner, const checkpoint::Progress& progress,
                                         bool include_replay);
// Restores a learner built from the same config and dimensions. Throws CheckpointError.
void RestoreCheckpoint(const checkpoint::Checkpoint& checkpoint, Learner* learner);

// The actor of a checkpoint as a policy (its normalisers, the clip and the action limits of
// the config it was trained with), without building a learner. Throws CheckpointError.
PolicySnapshot PolicyFromCheckpoint(const checkpoint::Checkpoint& checkpoint);

void WriteCheckpointFile(const checkpoint::Checkpoint& checkpoint,
                         const std::filesystem::path& path);
checkpoint::Checkpoint ReadCheckpointFile(const std::filesystem::path& path);

// Checkpoints of a run directory: <run>/checkpoints/ckpt-<updates, 12 digits>.gwck.
std::filesystem::path CheckpointPath(const std::filesystem::path& run_dir, int64_t updates);
// Newest first; empty if there are none. Refused checkpoints (*.gwck.refused) are not listed.
std::vector<std::filesystem::path> ListCheckpoints(const std::filesystem::path& run_dir);

// The newest checkpoint of a run directory that reads back whole, its file, and the newer ones
// that were refused on the way, each with its reason.
struct NewestCheckpoint {
  std::filesystem::path file;
  checkpoint::Checkpoint checkpoint;
  std::vector<std::string> refusals;
};
// Tries the checkpoints newest first. One that ReadCheckpointFile refuses (truncated, bit-flipped,
// not a checkpoint) is renamed to <name>.refused: kept for whoever wants to look at it, but no
// longer listed, so that pruning can never keep it in place of a good one. Throws
// CheckpointError naming every refusal if none reads back, and if there is none.
NewestCheckpoint ReadNewestGoodCheckpoint(const std::filesystem::path& run_dir);
// Deletes all but the newest keep_last.
void PruneCheckpoints(const std::filesystem::path& run_dir, int keep_last);

}  // namespace gw::learner
