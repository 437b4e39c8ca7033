// The digital twin's own records (gw-twin --run-dir), read back by the testbench for its report:
// the simulator's ground truth per published frame (twin_truth.csv) and every set-point the
// device received (twin_device.csv: velocity frames, a STOP as 0). The policy never sees them;
// the report sets them beside the bench's judgement, so the tracker's verdicts are checked and
// the loop's latency is measured to the device.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "actor_worker/testbench/bench_session.h"

namespace gw::actor {

struct TwinTruthRow {
  uint64_t frame_seq = 0;
  double stamp_s = 0;
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();
  std::string tip_branch;
  bool entangled = false;
  double published_s = 0;  // when the rendered frame went onto the domain (0: not recorded)
};

struct TwinDeviceRow {
  double received_s = 0;  // epoch seconds, when the frame's last byte arrived at the device
  double translation_mm_s = 0, rotation_rad_s = 0;
};

// Keyed by frame_seq. Throws std::runtime_error naming the file and line on a malformed row; a
// missing file is an empty record (a real bench has none).
std::map<uint64_t, TwinTruthRow> ReadTwinTruth(const std::filesystem::path& csv);
std::vector<TwinDeviceRow> ReadTwinDevice(const std::filesystem::path& csv);

// What the truth says of an episode that ended on frame `last_frame_seq`, by the task's rules:
// success (true tip within radius of the target), else entanglement (the simulator's signal at
// any frame of the episode), else wrong branch (the true tip's branch does not lead to the
// target's), else timeout. nullopt if the truth has no such frame.
std::optional<gw::learner::EpisodeOutcome> TrueOutcome(
    const std::map<uint64_t, TwinTruthRow>& truth, const gw::sim::VesselTree& vessel,
    const EvaluatedTrajectory& trajectory, uint64_t first_frame_seq, uint64_t last_frame_seq,
    double success_radius_mm);

// The loop's latency per step, to the velocity frame on the device. gw-manipulator acts on a
// command when it arrives, but ramps the set-point by its acceleration limits (10 ms ticks), so
// the device gets the command's values only after a ramp that can take 0.4 s. For each record
// with a command:
//  - acquired_to_device_s: the device's first velocity frame after command_sent_s that moves
//    towards the command: on every axis between the device's speed before the send and the
//    command (within 1e-3 relative), on one at least off the speed before; minus the frame's
//    acquisition stamp (the instant the twin imaged). A tick of the previous command's ramp
//    that falls between the send and the agent's reading of it (a millisecond or so) and moves
//    the same way is taken for it: a tick (10 ms) early at most.
//  - published_to_device_s: the same frame, minus the time the twin published the rendered
//    frame (rendering is the twin's imaging chain; what follows is the loop: tracker,
//    testbench, agent, serial link).
//  - acquired_to_setpoint_s: the first frame after the send with the command's values, the
//    ramp included.
// Left out: commands equal to the step before (they cannot be told from its repeats), commands
// equal to the device's speed before the send (nothing to see), and those without a frame
// within 0.5 s (the agent clamped or merged them).
struct LoopLatencies {
  std::vector<double> acquired_to_device_s;
  std::vector<double> published_to_device_s;  // only where the truth has published_s
  std::vector<double> acquired_to_setpoint_s;
};
LoopLatencies DeviceLatencies(const std::vector<BenchStepRecord>& steps,
                              const std::vector<TwinDeviceRow>& device,
                              const std::map<uint64_t, TwinTruthRow>& truth);

}  // namespace gw::actor
