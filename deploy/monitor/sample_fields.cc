#include "deploy/monitor/sample_fields.h"

#include <cinttypes>
#include <cstdio>

#include "idl/dds/policy_weights_crc.h"
#include "idl/dds/testbench_names.h"

namespace gw::monitor {

namespace rl = gw::rl::v2;
namespace tb = gw::tb::v2;

std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

namespace {

std::string Text(uint64_t value) { return std::to_string(value); }
std::string Text(uint32_t value) { return std::to_string(value); }
std::string Text(uint16_t value) { return std::to_string(value); }
std::string Text(bool value) { return value ? "true" : "false"; }
std::string Text(double value) { return FormatNumber(value); }
std::string Text(float value) { return FormatNumber(value); }

// "[N unit]". (Built by appending: GCC 12 warns falsely, -Wrestrict, on "[" + std::string.)
std::string Count(size_t n, const char* unit) {
  std::string text(1, '[');
  text.append(std::to_string(n)).append(1, ' ').append(unit).append(1, ']');
  return text;
}
template <class Sequence>
std::string Count(const Sequence& values, const char* unit) {
  return Count(values.size(), unit);
}

// A short float sequence in full, a long one as its count.
template <class Sequence>
std::string Values(const Sequence& values, size_t max_shown = 8) {
  if (values.size() > max_shown) return Count(values, "floats");
  std::string text(1, '[');
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) text.append(1, ' ');
    text.append(FormatNumber(values[i]));
  }
  return text.append(1, ']');
}

std::string Hex32(uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08" PRIx32, value);
  return text;
}

void AddNormalizer(Fields& fields, const std::string& name, const rl::Normalizer& n) {
  fields.emplace_back(name + ".mean", Values(n.mean()));
  fields.emplace_back(name + ".stddev", Values(n.stddev()));
  fields.emplace_back(name + ".clip", Text(n.clip()));
}

const char* ControlName(rl::ControlCommand command) {
  switch (command) {
    case rl::CONTROL_PAUSE:
      return "PAUSE";
    case rl::CONTROL_RESUME:
      return "RESUME";
    case rl::CONTROL_STOP:
      return "STOP";
    case rl::CONTROL_SET_NOISE:
      return "SET_NOISE";
    case rl::CONTROL_EVALUATE:
      return "EVALUATE";
  }
  return "?";
}

const char* PixelFormatName(tb::PixelFormat format) {
  switch (format) {
    case tb::PIXEL_MONO8:
      return "MONO8";
    case tb::PIXEL_MONO16:
      return "MONO16";
  }
  return "?";
}

const char* CommandModeName(tb::CommandMode mode) {
  switch (mode) {
    case tb::COMMAND_VELOCITY:
      return "VELOCITY";
    case tb::COMMAND_STOP:
      return "STOP";
    case tb::COMMAND_HOME:
      return "HOME";
    case tb::COMMAND_RESET_ESTOP:
      return "RESET_ESTOP";
    case tb::COMMAND_ESTOP:
      return "ESTOP";
    case tb::COMMAND_RELEASE:
      return "RELEASE";
  }
  return "?";
}

}  // namespace

const char* OutcomeName(rl::EpisodeOutcome outcome) {
  switch (outcome) {
    case rl::OUTCOME_NONE:
      return "NONE";
    case rl::OUTCOME_SUCCESS:
      return "SUCCESS";
    case rl::OUTCOME_WRONG_BRANCH:
      return "WRONG_BRANCH";
    case rl::OUTCOME_ENTANGLEMENT:
      return "ENTANGLEMENT";
    case rl::OUTCOME_TIMEOUT:
      return "TIMEOUT";
    case rl::OUTCOME_SIM_ERROR:
      return "SIM_ERROR";
  }
  return "?";
}

const char* ActorStateName(rl::ActorState state) {
  switch (state) {
    case rl::ACTOR_STARTING:
      return "STARTING";
    case rl::ACTOR_WAITING_FOR_WEIGHTS:
      return "WAITING_FOR_WEIGHTS";
    case rl::ACTOR_TRAINING:
      return "TRAINING";
    case rl::ACTOR_EVALUATING:
      return "EVALUATING";
    case rl::ACTOR_PAUSED:
      return "PAUSED";
    case rl::ACTOR_STOPPING:
      return "STOPPING";
  }
  return "?";
}

Fields FieldsOf(const rl::EpisodeChunk& s) {
  return {{"actor_id", Text(s.actor_id())},
          {"chunk_seq", Text(s.chunk_seq())},
          {"episode_id", Text(s.episode_id())},
          {"first_step", Text(s.first_step())},
          {"is_last", Text(s.is_last())},
          {"outcome", OutcomeName(s.outcome())},
          {"policy_version", Text(s.policy_version())},
          {"task_fingerprint", Text(s.task_fingerprint())},
          {"observation_dim", Text(s.observation_dim())},
          {"goal_dim", Text(s.goal_dim())},
          {"action_dim", Text(s.action_dim())},
          {"num_steps", Text(s.num_steps())},
          {"desired_goal", Values(s.desired_goal())},
          {"observation", Count(s.observation(), "floats")},
          {"achieved_goal", Count(s.achieved_goal(), "floats")},
          {"action", Count(s.action(), "floats")},
          {"final_observation", Count(s.final_observation(), "floats")},
          {"final_achieved_goal", Values(s.final_achieved_goal())}};
}

Fields FieldsOf(const rl::PolicyWeights& s) {
  std::string layout;
  for (const auto& tensor : s.layout()) {
    if (!layout.empty()) layout.append(1, ' ');
    layout.append(tensor.name()).append(1, '[');
    for (size_t i = 0; i < tensor.shape().size(); ++i) {
      if (i) layout.append(1, 'x');
      layout.append(std::to_string(tensor.shape()[i]));
    }
    layout.append(1, ']');
  }
  const bool crc_ok = gw::dds::PolicyWeightsCrc(s) == s.crc32();
  Fields fields = {{"version", Text(s.version())},
                   {"learner_updates", Text(s.learner_updates())},
                   {"layout_id", s.layout_id()},
                   {"layout", layout},
                   {"parameters", Count(s.parameters(), "floats")},
                   {"parameters_bytes", Text(static_cast<uint64_t>(s.parameters().size() * 4))},
                   {"crc32", Hex32(s.crc32())},
                   {"crc_ok", Text(crc_ok)}};
  AddNormalizer(fields, "observation_normalizer", s.observation_normalizer());
  AddNormalizer(fields, "goal_normalizer", s.goal_normalizer());
  fields.emplace_back("action_low", Values(s.action_low()));
  fields.emplace_back("action_high", Values(s.action_high()));
  fields.emplace_back("task_fingerprint", Text(s.task_fingerprint()));
  return fields;
}

Fields FieldsOf(const rl::ActorStatus& s) {
  return {{"actor_id", Text(s.actor_id())},
          {"hostname", s.hostname()},
          {"pid", Text(s.pid())},
          {"state", ActorStateName(s.state())},
          {"policy_version", Text(s.policy_version())},
          {"versions_behind", Text(s.versions_behind())},
          {"env_steps", Text(s.env_steps())},
          {"episodes", Text(s.episodes())},
          {"last_chunk_seq", Text(s.last_chunk_seq())},
          {"env_steps_per_s", Text(s.env_steps_per_s())},
          {"noise_scale", Text(s.noise_scale())},
          {"uptime_s", Text(s.uptime_s())},
          {"task_fingerprint", Text(s.task_fingerprint())},
          {"task_config", Count(s.task_config().size(), "bytes")}};
}

Fields FieldsOf(const rl::ActorControl& s) {
  return {{"actor_id", Text(s.actor_id())},           {"command_seq", Text(s.command_seq())},
          {"command", ControlName(s.command())},      {"noise_scale", Text(s.noise_scale())},
          {"eval_episodes", Text(s.eval_episodes())}, {"eval_round", Text(s.eval_round())}};
}

Fields FieldsOf(const rl::EvalResult& s) {
  return {{"actor_id", Text(s.actor_id())},
          {"eval_round", Text(s.eval_round())},
          {"policy_version", Text(s.policy_version())},
          {"episode_index", Text(s.episode_index())},
          {"target_branch", s.target_branch()},
          {"target_mm", Values(s.target_mm())},
          {"outcome", OutcomeName(s.outcome())},
          {"steps", Text(s.steps())},
          {"time_s", Text(s.time_s())},
          {"final_distance_mm", Text(s.final_distance_mm())},
          {"tip_branch", s.tip_branch()},
          {"rotation_sign_changes_per_s", Text(s.rotation_sign_changes_per_s())}};
}

Fields FieldsOf(const rl::TrainingStats& s) {
  return {{"env_steps", Text(s.env_steps())},
          {"updates", Text(s.updates())},
          {"episodes", Text(s.episodes())},
          {"policy_version", Text(s.policy_version())},
          {"replay_transitions", Text(s.replay_transitions())},
          {"chunks_rejected", Text(s.chunks_rejected())},
          {"episodes_dropped", Text(s.episodes_dropped())},
          {"eval_round", Text(s.eval_round())},
          {"success_rate", Text(s.success_rate())},
          {"env_steps_per_s", Text(s.env_steps_per_s())},
          {"updates_per_s", Text(s.updates_per_s())},
          {"critic_loss", Text(s.critic_loss())},
          {"actor_loss", Text(s.actor_loss())},
          {"q_mean", Text(s.q_mean())},
          {"live_actors", Text(s.live_actors())},
          {"wall_time_s", Text(s.wall_time_s())}};
}

Fields FieldsOf(const rl::IngestGate& s) {
  return {{"open", Text(s.open())},
          {"waiting_episodes", Text(s.waiting_episodes())},
          {"close_at_episodes", Text(s.close_at_episodes())},
          {"open_at_episodes", Text(s.open_at_episodes())},
          {"gate_seq", Text(s.gate_seq())}};
}

Fields FieldsOf(const tb::FluoroFrame& s) {
  return {{"frame_seq", Text(s.frame_seq())},
          {"stamp_s", Text(s.stamp_s())},
          {"width", Text(s.width())},
          {"height", Text(s.height())},
          {"format", PixelFormatName(s.format())},
          {"pixel_pitch_mm", Text(s.pixel_pitch_mm())},
          {"pixels", Count(s.pixels().size(), "bytes")}};
}

Fields FieldsOf(const tb::TrackingPoints& s) {
  return {{"frame_seq", Text(s.frame_seq())},
          {"stamp_s", Text(s.stamp_s())},
          {"tip_valid", Text(s.tip_valid())},
          {"spacing_mm", Text(s.spacing_mm())},
          {"confidence", Text(s.confidence())},
          {"points_image_mm", Values(s.points_image_mm(), 10)},
          {"points_world_mm", Values(s.points_world_mm(), 15)},
          {"tip_branch", s.tip_branch()},
          {"reason", s.reason()}};
}

Fields FieldsOf(const tb::ManipulatorCommand& s) {
  return {{"seq", Text(s.seq())},
          {"stamp_s", Text(s.stamp_s())},
          {"mode", CommandModeName(s.mode())},
          {"rotation_rad_s", Text(s.rotation_rad_s())},
          {"translation_mm_s", Text(s.translation_mm_s())},
          {"source", s.source()}};
}

Fields FieldsOf(const tb::ManipulatorState& s) {
  return {{"last_command_seq", Text(s.last_command_seq())},
          {"stamp_s", Text(s.stamp_s())},
          {"mode", gw::dds::ManipulatorModeName(s.mode())},
          {"homed", Text(s.homed())},
          {"estop_latched", Text(s.estop_latched())},
          {"inserted_mm", Text(s.inserted_mm())},
          {"rotation_rad", Text(s.rotation_rad())},
          {"translation_speed_mm_s", Text(s.translation_speed_mm_s())},
          {"rotation_speed_rad_s", Text(s.rotation_speed_rad_s())},
          {"fault", s.fault()},
          {"reason", s.reason()},
          {"operator_in_control", Text(s.operator_in_control())},
          {"clamped_commands", Text(s.clamped_commands())},
          {"refused_commands", Text(s.refused_commands())}};
}

}  // namespace gw::monitor
