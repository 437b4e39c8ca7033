#include "tests/support/wire_samples.h"

#include <vector>

#include "idl/dds/policy_weights_crc.h"

namespace gw::testing {
namespace {

// SplitMix64: a full-period, well-mixed sequence from any seed.
class Sequence {
 public:
  explicit Sequence(uint64_t seed) : state_(seed) {}
  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float Float() { return static_cast<float>(Next() >> 40) / static_cast<float>(1 << 24) - 0.5f; }
  std::vector<float> Floats(size_t n) {
    std::vector<float> out(n);
    for (auto& v : out) v = Float();
    return out;
  }
  uint32_t U32() { return static_cast<uint32_t>(Next()); }

 private:
  uint64_t state_;
};

}  // namespace

gw::rl::v2::EpisodeChunk MakeEpisodeChunk(uint64_t seed, uint32_t steps) {
  Sequence s(seed);
  gw::rl::v2::EpisodeChunk c;
  c.actor_id(s.U32() % 64);
  c.chunk_seq(s.Next() % 100000);
  c.episode_id(s.Next() % 10000);
  c.first_step(s.U32() % 300);
  c.is_last(true);
  c.outcome(gw::rl::v2::OUTCOME_WRONG_BRANCH);
  c.policy_version(s.Next() % 5000);
  c.observation_dim(36);
  c.goal_dim(3);
  c.action_dim(2);
  c.num_steps(steps);
  c.desired_goal(s.Floats(3));
  c.observation(s.Floats(36 * steps));
  c.achieved_goal(s.Floats(3 * steps));
  c.action(s.Floats(2 * steps));
  c.final_observation(s.Floats(36));
  c.final_achieved_goal(s.Floats(3));
  return c;
}

gw::rl::v2::PolicyWeights MakePolicyWeights(uint64_t seed, size_t parameter_count) {
  Sequence s(seed);
  gw::rl::v2::PolicyWeights w;
  w.version(seed);
  w.learner_updates(s.Next() % 1000000);
  w.layout_id("mlp-3x256-tanh");
  gw::rl::v2::TensorLayout layer;
  layer.name("actor/0/weight");
  layer.shape({static_cast<uint32_t>(parameter_count), 1});
  layer.offset(0);
  w.layout({layer});
  w.parameters(s.Floats(parameter_count));
  gw::rl::v2::Normalizer obs;
  obs.mean(s.Floats(36));
  obs.stddev(s.Floats(36));
  obs.clip(5.0f);
  w.observation_normalizer(obs);
  gw::rl::v2::Normalizer goal;
  goal.mean(s.Floats(3));
  goal.stddev(s.Floats(3));
  goal.clip(5.0f);
  w.goal_normalizer(goal);
  w.action_low({-6.28f, -10.0f});
  w.action_high({6.28f, 10.0f});
  w.crc32(gw::dds::PolicyWeightsCrc(w));
  return w;
}

gw::rl::v2::ActorStatus MakeActorStatus(uint64_t seed, uint32_t actor_id) {
  Sequence s(seed);
  gw::rl::v2::ActorStatus a;
  a.actor_id(actor_id);
  a.hostname("host-" + std::to_string(s.U32() % 100));
  a.pid(s.U32() % 65536);
  a.state(gw::rl::v2::ACTOR_TRAINING);
  a.policy_version(s.Next() % 1000);
  a.versions_behind(s.Next() % 5);
  a.env_steps(s.Next() % 1000000);
  a.episodes(s.Next() % 10000);
  a.last_chunk_seq(s.Next() % 100000);
  a.env_steps_per_s(s.Float() * 1000.0f);
  a.noise_scale(1.0f);
  a.uptime_s(static_cast<double>(s.U32() % 100000) / 10.0);
  return a;
}

gw::rl::v2::ActorControl MakeActorControl(uint64_t seed) {
  Sequence s(seed);
  gw::rl::v2::ActorControl c;
  c.actor_id(s.U32() % 64);
  c.command_seq(s.Next() % 1000);
  c.command(gw::rl::v2::CONTROL_EVALUATE);
  c.noise_scale(s.Float());
  c.eval_episodes(10);
  c.eval_round(s.Next() % 100);
  return c;
}

gw::rl::v2::EvalResult MakeEvalResult(uint64_t seed) {
  Sequence s(seed);
  gw::rl::v2::EvalResult e;
  e.actor_id(s.U32() % 64);
  e.eval_round(s.Next() % 100);
  e.policy_version(s.Next() % 1000);
  e.episode_index(s.U32() % 150);
  e.target_branch("vena_hepatica_dextra_2");
  e.target_mm({s.Float() * 100, s.Float() * 100, s.Float() * 100});
  e.outcome(gw::rl::v2::OUTCOME_SUCCESS);
  e.steps(s.U32() % 300);
  e.time_s(s.Float() * 40);
  e.final_distance_mm(s.Float() * 15);
  e.tip_branch("vena_hepatica_dextra");
  e.rotation_sign_changes_per_s(s.Float());
  return e;
}

gw::rl::v2::TrainingStats MakeTrainingStats(uint64_t seed) {
  Sequence s(seed);
  gw::rl::v2::TrainingStats t;
  t.env_steps(s.Next() % 100000000);
  t.updates(s.Next() % 1000000);
  t.episodes(s.Next() % 100000);
  t.policy_version(s.Next() % 10000);
  t.replay_transitions(s.Next() % 1000000);
  t.chunks_rejected(s.Next() % 10);
  t.episodes_dropped(s.Next() % 10);
  t.eval_round(s.Next() % 100);
  t.success_rate(s.Float() + 0.5f);
  t.env_steps_per_s(s.Float() * 10000);
  t.updates_per_s(s.Float() * 100);
  t.critic_loss(s.Float());
  t.actor_loss(s.Float());
  t.q_mean(s.Float() * 10);
  t.live_actors(15);
  t.wall_time_s(static_cast<double>(s.U32() % 100000));
  return t;
}

gw::rl::v2::IngestGate MakeIngestGate(uint64_t seed) {
  Sequence s(seed);
  gw::rl::v2::IngestGate g;
  g.open(s.Next() % 2 == 0);
  g.waiting_episodes(s.U32() % 64);
  g.close_at_episodes(30);
  g.open_at_episodes(15);
  g.gate_seq(s.Next() % 100000);
  return g;
}

gw::tb::v2::FluoroFrame MakeFluoroFrame(uint64_t seed, uint16_t width, uint16_t height) {
  Sequence s(seed);
  gw::tb::v2::FluoroFrame f;
  f.frame_seq(s.Next() % 100000);
  f.stamp_s(1.7e9 + static_cast<double>(s.U32() % 1000));
  f.width(width);
  f.height(height);
  f.format(gw::tb::v2::PIXEL_MONO8);
  f.pixel_pitch_mm(0.3f);
  std::vector<uint8_t> pixels(static_cast<size_t>(width) * height);
  for (auto& p : pixels) p = static_cast<uint8_t>(s.Next());
  f.pixels(std::move(pixels));
  return f;
}

gw::tb::v2::TrackingPoints MakeTrackingPoints(uint64_t seed) {
  Sequence s(seed);
  gw::tb::v2::TrackingPoints t;
  t.frame_seq(s.Next() % 100000);
  t.stamp_s(1.7e9 + static_cast<double>(s.U32() % 1000));
  t.tip_valid(true);
  t.spacing_mm(1.0f);
  t.confidence(0.9f);
  t.points_image_mm(s.Floats(10));
  t.points_world_mm(s.Floats(15));
  t.tip_branch("branch_" + std::to_string(s.U32() % 10));
  return t;
}

gw::tb::v2::ManipulatorCommand MakeManipulatorCommand(uint64_t seed) {
  Sequence s(seed);
  gw::tb::v2::ManipulatorCommand c;
  c.seq(s.Next() % 100000);
  c.stamp_s(1.7e9 + static_cast<double>(s.U32() % 1000));
  c.mode(gw::tb::v2::COMMAND_VELOCITY);
  c.rotation_rad_s(s.Float() * 6.0f);
  c.translation_mm_s(s.Float() * 10.0f);
  c.source("policy");
  return c;
}

gw::tb::v2::ManipulatorState MakeManipulatorState(uint64_t seed) {
  Sequence s(seed);
  gw::tb::v2::ManipulatorState m;
  m.last_command_seq(s.Next() % 100000);
  m.stamp_s(1.7e9 + static_cast<double>(s.U32() % 1000));
  m.mode(gw::tb::v2::MANIPULATOR_MOVING);
  m.homed(true);
  m.estop_latched(false);
  m.inserted_mm(s.Float() * 300 + 150);
  m.rotation_rad(s.Float() * 10);
  m.translation_speed_mm_s(s.Float() * 10);
  m.rotation_speed_rad_s(s.Float() * 6);
  m.fault("");
  return m;
}

}  // namespace gw::testing
