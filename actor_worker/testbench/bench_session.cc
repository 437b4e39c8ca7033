#include "actor_worker/testbench/bench_session.h"

#include <cstdio>
#include <sstream>

namespace gw::actor {

namespace {

BenchStepRecord RecordOf(const BenchWireEnvironment& bench, const WireFrame& frame, int episode,
                         int step) {
  const TrackedFrame& f = bench.last_frame();
  BenchStepRecord r;
  r.episode = episode;
  r.step = step;
  r.frame_seq = f.frame_seq;
  r.frame_stamp_s = f.stamp_s;
  r.received_s = f.received_s;
  if (!frame.tracking_image_mm.empty()) r.tip_image_mm = frame.tracking_image_mm.front();
  r.tip_world_mm = frame.tip_mm;
  r.tip_branch = f.tip_branch;
  r.inserted_mm = frame.inserted_mm;
  r.base_angle_rad = frame.base_angle_rad;
  return r;
}

}  // namespace

BenchEpisodeResult RunBenchEpisode(NavigationTask* task, BenchWireEnvironment* bench,
                                   ActionSource* policy, const EvaluationTarget& target,
                                   int episode_index, const std::atomic<bool>* stop,
                                   const std::function<void(const BenchStepRecord&)>& on_step) {
  BenchEpisodeResult result;
  result.policy_version = policy->version();
  result.policy = policy->description();
  EvaluatedTrajectory& trajectory = result.trajectory;
  trajectory.main_branch = target.main_branch;
  trajectory.target_branch = target.target_branch;
  trajectory.target_mm = target.point_mm;
  const gw::learner::EpisodeDims d = task->dims();
  if (policy->input_dim() != d.observation + d.goal_input)
    throw std::invalid_argument("the policy takes " + std::to_string(policy->input_dim()) +
                                " inputs, this task's observation and goal have " +
                                std::to_string(d.observation + d.goal_input));
  const int max_steps = task->max_episode_steps();
  gw::learner::Episode& e = result.episode;
  e.observations.resize(d.observation, max_steps + 1);
  e.achieved_goal_inputs.resize(d.goal_input, max_steps + 1);
  e.achieved_goals.resize(d.goal, max_steps + 1);
  e.actions.resize(d.action, max_steps);
  e.evaluation = true;
  e.policy_version = policy->version();
  int t = 0;
  try {
    GoalStep step = task->ResetWithTarget(target.point_mm, target.target_branch);
    e.goal_input = task->goal_input();
    e.goal = task->goal();
    e.target_label = task->goal_label();
    trajectory.tip_mm.push_back(task->frame().tip_mm);
    float last_rotation = 0;
    while (true) {
      e.observations.col(t) = *step.observation;
      e.achieved_goal_inputs.col(t) = *step.achieved_goal_input;
      e.achieved_goals.col(t) = *step.achieved_goal;
      BenchStepRecord record = RecordOf(*bench, task->frame(), episode_index, t);
      if (step.done || t == max_steps) {
        result.steps.push_back(record);
        if (on_step) on_step(record);
        break;
      }
      if (stop != nullptr && stop->load()) {
        result.stopped = true;
        result.error = "stopped";
        break;
      }
      const gw::learner::VectorF action = policy->Act(*step.observation, task->goal_input());
      if (action.size() != d.action)
        throw std::invalid_argument("the policy gave " + std::to_string(action.size()) +
                                    " actions, the task has " + std::to_string(d.action));
      if (action[0] != 0 && last_rotation != 0 && (action[0] > 0) != (last_rotation > 0)) {
        ++result.rotation_sign_changes;
      }
      if (action[0] != 0) last_rotation = action[0];
      e.actions.col(t) = action;
      const gw::sim::ActionLimits limits = bench->limits();
      record.rotation_rad_s = action[0] * limits.max_rotation_rad_s;
      record.translation_mm_s = action[1] * limits.max_translation_mm_s;
      step = task->Step(action);
      record.command_sent_s = bench->command_sent_s();
      result.steps.push_back(record);
      if (on_step) on_step(record);
      trajectory.tip_mm.push_back(task->frame().tip_mm);
      ++t;
    }
  } catch (const EnvironmentError& error) {
    result.error = error.what();
    result.stopped = stop != nullptr && stop->load();
  }
  bench->Stop();
  e.observations.conservativeResize(Eigen::NoChange, t + 1);
  e.achieved_goal_inputs.conservativeResize(Eigen::NoChange, t + 1);
  e.achieved_goals.conservativeResize(Eigen::NoChange, t + 1);
  e.actions.conservativeResize(Eigen::NoChange, t);
  trajectory.steps = t;
  trajectory.duration_s = t * task->control_period_s();
  if (result.error.empty()) {
    trajectory.outcome = task->outcome();
    e.outcome = task->outcome();
  }
  return result;
}

std::string BenchStepCsvHeader() {
  return "episode,step,frame_seq,frame_stamp_s,received_s,tip_image_x_mm,tip_image_z_mm,"
         "tip_x_mm,tip_y_mm,tip_z_mm,tip_branch,inserted_mm,base_angle_rad,rotation_rad_s,"
         "translation_mm_s,command_sent_s";
}

std::string BenchStepCsvRow(const BenchStepRecord& r) {
  char text[512];
  std::snprintf(text, sizeof text,
                "%d,%d,%llu,%.6f,%.6f,%.3f,%.3f,%.3f,%.3f,%.3f,%s,%.3f,%.4f,%.4f,%.4f,%.6f",
                r.episode, r.step, static_cast<unsigned long long>(r.frame_seq), r.frame_stamp_s,
                r.received_s, r.tip_image_mm.x(), r.tip_image_mm.y(), r.tip_world_mm.x(),
                r.tip_world_mm.y(), r.tip_world_mm.z(), r.tip_branch.c_str(), r.inserted_mm,
                r.base_angle_rad, r.rotation_rad_s, r.translation_mm_s, r.command_sent_s);
  return text;
}

}  // namespace gw::actor
