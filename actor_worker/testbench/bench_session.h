// One testbench episode: the navigation task over the bench (BenchWireEnvironment) under a
// policy, to a given target, recorded step by step, as gw-eval's evaluation episodes run in
// simulation: deterministic actions, the same outcomes, the same report rows.
//
// A step record holds what the bench saw and did: the tracked frame (its acquisition and
// arrival times), the back-projected tip, the encoders, and the command the frame led to with
// the time it was sent. An episode the bench could not finish (EnvironmentError: tracking lost,
// the manipulator stopped executing, the tracker gone) has its reason in `error`; it is no row
// of the report.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "actor_worker/task/evaluation_report.h"
#include "actor_worker/testbench/action_source.h"
#include "actor_worker/testbench/bench_wire_environment.h"
#include "learner/learning/episode.h"

namespace gw::actor {

struct BenchStepRecord {
  int episode = 0;
  int step = 0;
  uint64_t frame_seq = 0;
  double frame_stamp_s = 0;                                // acquisition (epoch seconds)
  double received_s = 0;                                   // arrival at the testbench
  Eigen::Vector2d tip_image_mm = Eigen::Vector2d::Zero();  // rel. insertion, as observed
  Eigen::Vector3d tip_world_mm = Eigen::Vector3d::Zero();  // back-projected
  std::string tip_branch;
  double inserted_mm = 0, base_angle_rad = 0;
  // The command this frame led to, and when it went out (0: none, the episode ended here).
  double rotation_rad_s = 0, translation_mm_s = 0;
  double command_sent_s = 0;
};

struct BenchEpisodeResult {
  EvaluatedTrajectory trajectory;
  int rotation_sign_changes = 0;
  int64_t policy_version = -1;
  std::string policy;            // ActionSource::description()
  std::string error;             // why the bench ended the episode; empty for a finished one
  gw::learner::Episode episode;  // as the learner stores it (bench experience)
  std::vector<BenchStepRecord> steps;
  bool stopped = false;  // *stop was set
};

// Runs one episode to `target`: Reset (the wire back to the start), then policy steps until
// the task ends it, *stop is set, or the bench fails; the wire is stopped at the end either way.
// on_step (optional) sees every record as it is made (videos, live logs).
BenchEpisodeResult RunBenchEpisode(NavigationTask* task, BenchWireEnvironment* bench,
                                   ActionSource* policy, const EvaluationTarget& target,
                                   int episode_index, const std::atomic<bool>* stop,
                                   const std::function<void(const BenchStepRecord&)>& on_step = {});

// Per-step records as CSV: a header, then one row per record.
std::string BenchStepCsvHeader();
std::string BenchStepCsvRow(const BenchStepRecord& r);

}  // namespace gw::actor
