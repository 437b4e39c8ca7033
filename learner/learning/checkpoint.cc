#include "learner/learning/checkpoint.h"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "deploy/runtime/atomic_file.h"
#include "deploy/runtime/crc32.h"

namespace gw::learner {
namespace {

namespace ck = checkpoint;
constexpr char kFormat[] = "gwnav.learner_checkpoint.v1";
constexpr char kMagic[4] = {'G', 'W', 'C', 'K'};
constexpr uint32_t kFileVersion = 1;
constexpr size_t kHeaderBytes = 4 + 4 + 8 + 4;

template <typename T>
std::string Bytes(const T* data, size_t count) {
  return std::string(reinterpret_cast<const char*>(data), count * sizeof(T));
}

template <typename T>
void FromBytes(const std::string& bytes, size_t count, T* out, const char* what) {
  if (bytes.size() != count * sizeof(T)) {
    throw CheckpointError(std::string("checkpoint: ") + what + " holds " +
                          std::to_string(bytes.size()) + " bytes, expected " +
                          std::to_string(count * sizeof(T)));
  }
  std::memcpy(out, bytes.data(), bytes.size());
}

ck::Network SaveNetwork(const Mlp& net) {
  ck::Network n;
  for (int w : net.shape().Widths()) n.add_widths(w);
  n.set_tanh_output(net.shape().output == OutputActivation::kTanh);
  n.set_parameters(Bytes(net.parameters().data(), net.parameters().size()));
  return n;
}

void LoadNetwork(const ck::Network& n, Mlp* net, const char* what) {
  const std::vector<int> widths = net->shape().Widths();
  if (std::vector<int>(n.widths().begin(), n.widths().end()) != widths ||
      n.tanh_output() != (net->shape().output == OutputActivation::kTanh)) {
    throw CheckpointError(std::string("checkpoint: the ") + what +
                          " has another shape than this config's network");
  }
  FromBytes(n.parameters(), net->parameters().size(), net->parameters().data(), what);
}

ck::Optimizer SaveOptimizer(const Adam& adam) {
  ck::Optimizer o;
  const AdamState& s = adam.state();
  o.set_first_moment(Bytes(s.first_moment.data(), s.first_moment.size()));
  o.set_second_moment(Bytes(s.second_moment.data(), s.second_moment.size()));
  o.set_steps(s.steps);
  o.set_learning_rate(adam.learning_rate());
  return o;
}

void LoadOptimizer(const ck::Optimizer& o, Adam* adam, const char* what) {
  AdamState s = adam->state();
  FromBytes(o.first_moment(), s.first_moment.size(), s.first_moment.data(), what);
  FromBytes(o.second_moment(), s.second_moment.size(), s.second_moment.data(), what);
  s.steps = o.steps();
  if (!(o.learning_rate() > 0))
    throw CheckpointError(std::string("checkpoint: ") + what + " learning rate <= 0");
  adam->set_state(s);
  adam->set_learning_rate(o.learning_rate());
}

ck::Normalizer SaveNormalizer(const RunningNormalizer& n) {
  ck::Normalizer out;
  out.set_sum_f64(Bytes(n.stats().sum.data(), n.stats().sum.size()));
  out.set_sum_squares_f64(Bytes(n.stats().sum_squares.data(), n.stats().sum_squares.size()));
  out.set_count(n.stats().count);
  return out;
}

void LoadNormalizer(const ck::Normalizer& in, RunningNormalizer* n, const char* what) {
  NormalizerStats s = n->stats();
  FromBytes(in.sum_f64(), s.sum.size(), s.sum.data(), what);
  FromBytes(in.sum_squares_f64(), s.sum_squares.size(), s.sum_squares.data(), what);
  s.count = in.count();
  n->set_stats(s);
}

std::string Columns(const MatrixF& m, int64_t cols) {
  return Bytes(m.data(), static_cast<size_t>(m.rows() * cols));
}

void LoadColumns(const std::string& bytes, int64_t cols, MatrixF* m, const char* what) {
  FromBytes(bytes, static_cast<size_t>(m->rows() * cols), m->data(), what);
}

ck::Replay SaveReplay(const ReplayStorage& s) {
  ck::Replay r;
  const int64_t used = s.high_water;
  r.set_capacity_slots(s.capacity_slots);
  r.set_used_slots(used);
  r.set_observations(Columns(s.observations, used));
  r.set_achieved_goal_inputs(Columns(s.achieved_goal_inputs, used));
  r.set_achieved_goals(Columns(s.achieved_goals, used));
  r.set_actions(Columns(s.actions, used));
  r.set_goal_inputs(Columns(s.goal_inputs, used));
  r.set_goals(Columns(s.goals, used));
  r.set_episode_start_i64(Bytes(s.episode_start.data(), used));
  r.set_episode_transitions_i32(Bytes(s.episode_transitions.data(), used));
  r.set_write_slot(s.write_slot);
  for (const ReplayEpisodeRecord& e : s.live) {
    ck::EpisodeRecord* out = r.add_live();
    out->set_start_slot(e.start_slot);
    out->set_transitions(e.transitions);
  }
  r.set_live_transitions(s.live_transitions);
  r.set_inserted_episodes(s.inserted_episodes);
  r.set_inserted_transitions(s.inserted_transitions);
  return r;
}

ReplayStorage LoadReplay(const ck::Replay& r, const EpisodeDims& dims) {
  const int64_t n = r.capacity_slots(), used = r.used_slots();
  if (n < 2 || used < 0 || used > n) throw CheckpointError("checkpoint: replay sizes out of range");
  ReplayStorage s = EmptyReplayStorage(dims, n);
  LoadColumns(r.observations(), used, &s.observations, "replay observations");
  LoadColumns(r.achieved_goal_inputs(), used, &s.achieved_goal_inputs,
              "replay achieved goal inputs");
  LoadColumns(r.achieved_goals(), used, &s.achieved_goals, "replay achieved goals");
  LoadColumns(r.actions(), used, &s.actions, "replay actions");
  LoadColumns(r.goal_inputs(), used, &s.goal_inputs, "replay goal inputs");
  LoadColumns(r.goals(), used, &s.goals, "replay goals");
  FromBytes(r.episode_start_i64(), used, s.episode_start.data(), "replay episode starts");
  FromBytes(r.episode_transitions_i32(), used, s.episode_transitions.data(),
            "replay episode lengths");
  s.write_slot = r.write_slot();
  s.high_water = used;
  for (const ck::EpisodeRecord& e : r.live()) s.live.push_back({e.start_slot(), e.transitions()});
  s.live_transitions = r.live_transitions();
  s.inserted_episodes = r.inserted_episodes();
  s.inserted_transitions = r.inserted_transitions();
  return s;
}

}  // namespace

ck::Checkpoint CaptureCheckpoint(Learner& learner, const ck::Progress& progress,
                                 bool include_replay) {
  ck::Checkpoint c;
  c.set_format(kFormat);
  const EpisodeDims& d = learner.dims();
  c.set_observation_dim(d.observation);
  c.set_goal_input_dim(d.goal_input);
  c.set_goal_dim(d.goal);
  c.set_action_dim(d.action);
  Ddpg& ddpg = learner.ddpg();
  *c.mutable_actor() = SaveNetwork(ddpg.actor());
  *c.mutable_critic() = SaveNetwork(ddpg.critic());
  *c.mutable_actor_target() = SaveNetwork(ddpg.actor_target());
  *c.mutable_critic_target() = SaveNetwork(ddpg.critic_target());
  *c.mutable_actor_optimizer() = SaveOptimizer(ddpg.actor_optimizer());
  *c.mutable_critic_optimizer() = SaveOptimizer(ddpg.critic_optimizer());
  *c.mutable_observation_normalizer() = SaveNormalizer(ddpg.observation_normalizer());
  *c.mutable_goal_normalizer() = SaveNormalizer(ddpg.goal_normalizer());
  if (include_replay) {
    *c.mutable_replay() =
        learner.replay().Read([](const ReplayStorage& s) { return SaveReplay(s); });
  }
  const LearnerCounters counters = learner.counters();
  c.set_updates(counters.updates);
  c.set_policy_version(counters.policy_version);
  c.set_ingested_episodes(counters.ingested_episodes);
  c.set_ingested_transitions(counters.ingested_transitions);
  c.set_rejected_episodes(counters.rejected_episodes);
  const RateLimiterCounts limiter = learner.rate_limiter().counts();
  c.set_rate_limiter_inserted(limiter.inserted);
  c.set_rate_limiter_sampled(limiter.sampled);
  std::ostringstream rng;
  rng << learner.rng();
  c.set_learner_rng(rng.str());
  *c.mutable_progress() = progress;
  std::string config_text;
  google::protobuf::TextFormat::PrintToString(learner.config(), &config_text);
  c.set_effective_config(config_text);
  c.set_action_low(Bytes(learner.action_low().data(), learner.action_low().size()));
  c.set_action_high(Bytes(learner.action_high().data(), learner.action_high().size()));
  return c;
}

void RestoreCheckpoint(const ck::Checkpoint& c, Learner* learner) {
  if (c.format() != kFormat) {
    throw CheckpointError("checkpoint: format '" + c.format() + "', expected '" + kFormat + "'");
  }
  const EpisodeDims& d = learner->dims();
  const EpisodeDims saved{c.observation_dim(), c.goal_input_dim(), c.goal_dim(), c.action_dim()};
  if (!(saved == d)) {
    throw CheckpointError(
        "checkpoint: task dimensions (observation " + std::to_string(saved.observation) +
        ", goal " + std::to_string(saved.goal_input) + ") differ from this config's (" +
        std::to_string(d.observation) + ", " + std::to_string(d.goal_input) + ")");
  }
  Ddpg& ddpg = learner->ddpg();
  LoadNetwork(c.actor(), &ddpg.actor(), "actor");
  LoadNetwork(c.critic(), &ddpg.critic(), "critic");
  LoadNetwork(c.actor_target(), &ddpg.actor_target(), "actor target");
  LoadNetwork(c.critic_target(), &ddpg.critic_target(), "critic target");
  LoadOptimizer(c.actor_optimizer(), &ddpg.actor_optimizer(), "actor optimizer");
  LoadOptimizer(c.critic_optimizer(), &ddpg.critic_optimizer(), "critic optimizer");
  LoadNormalizer(c.observation_normalizer(), &ddpg.observation_normalizer(),
                 "observation normaliser");
  LoadNormalizer(c.goal_normalizer(), &ddpg.goal_normalizer(), "goal normaliser");
  if (c.has_replay()) {
    try {
      learner->replay().Restore(LoadReplay(c.replay(), d));
    } catch (const std::invalid_argument& e) {
      throw CheckpointError(e.what());
    }
  }
  std::istringstream rng(c.learner_rng());
  rng >> learner->rng();
  if (rng.fail()) throw CheckpointError("checkpoint: the learner RNG state does not parse");
  learner->rate_limiter().set_counts({c.rate_limiter_inserted(), c.rate_limiter_sampled()});
  LearnerCounters counters;
  counters.updates = c.updates();
  counters.policy_version = c.policy_version();
  counters.ingested_episodes = c.ingested_episodes();
  counters.ingested_transitions = c.ingested_transitions();
  counters.rejected_episodes = c.rejected_episodes();
  learner->RestoreCounters(counters);
}

PolicySnapshot PolicyFromCheckpoint(const ck::Checkpoint& c) {
  if (c.format() != kFormat) {
    throw CheckpointError("checkpoint: format '" + c.format() + "', expected '" + kFormat + "'");
  }
  gw::config::LearnerConfig config;
  if (!google::protobuf::TextFormat::ParseFromString(c.effective_config(), &config)) {
    throw CheckpointError("checkpoint: its effective config does not parse");
  }
  const std::vector<int> widths(c.actor().widths().begin(), c.actor().widths().end());
  if (widths.size() < 2 || !c.actor().tanh_output() ||
      widths.front() != c.observation_dim() + c.goal_input_dim() ||
      widths.back() != c.action_dim()) {
    throw CheckpointError("checkpoint: the actor's shape does not match its task dimensions");
  }
  MlpShape shape{widths.front(), std::vector<int>(widths.begin() + 1, widths.end() - 1),
                 widths.back(), OutputActivation::kTanh};
  std::mt19937_64 unused(0);
  Mlp actor(shape, &unused);
  LoadNetwork(c.actor(), &actor, "actor");
  const double clip = config.normalizer().clip(), eps = config.normalizer().epsilon();
  RunningNormalizer obs(c.observation_dim(), clip, eps), goal(c.goal_input_dim(), clip, eps);
  LoadNormalizer(c.observation_normalizer(), &obs, "observation normaliser");
  LoadNormalizer(c.goal_normalizer(), &goal, "goal normaliser");
  PolicySnapshot s;
  s.version = c.policy_version();
  s.learner_updates = c.updates();
  s.actor_shape = shape;
  s.actor_parameters = actor.parameters();
  s.observation_mean = obs.mean();
  s.observation_std = obs.std();
  s.goal_mean = goal.mean();
  s.goal_std = goal.std();
  s.clip = static_cast<float>(clip);
  s.action_low = VectorF(c.action_dim());
  s.action_high = VectorF(c.action_dim());
  if (c.action_low().empty() && c.action_dim() == 2) {
    // Checkpoints before the limits were stored: the navigation task's symmetric limits.
    s.action_low << -static_cast<float>(config.task().max_rotation_speed_rad_s()),
        -static_cast<float>(config.task().max_translation_speed_mm_s());
    s.action_high = -s.action_low;
  } else {
    FromBytes(c.action_low(), c.action_dim(), s.action_low.data(), "action_low");
    FromBytes(c.action_high(), c.action_dim(), s.action_high.data(), "action_high");
  }
  const std::string error = CheckSnapshot(s);
  if (!error.empty()) throw CheckpointError("checkpoint: its policy is inconsistent: " + error);
  return s;
}

void WriteCheckpointFile(const ck::Checkpoint& c, const std::filesystem::path& path) {
  std::string payload;
  if (!c.SerializeToString(&payload)) throw CheckpointError("checkpoint: serialisation failed");
  std::string file(kHeaderBytes, '\0');
  const uint64_t size = payload.size();
  const uint32_t crc = gw::deploy::Crc32(payload.data(), payload.size());
  std::memcpy(file.data(), kMagic, 4);
  std::memcpy(file.data() + 4, &kFileVersion, 4);
  std::memcpy(file.data() + 8, &size, 8);
  std::memcpy(file.data() + 16, &crc, 4);
  file += payload;
  std::filesystem::create_directories(path.parent_path());
  gw::deploy::WriteFileAtomically(path, file);
}

ck::Checkpoint ReadCheckpointFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path.string() + ": cannot open");
  std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const std::string& what) {
    return CheckpointError(path.string() + ": " + what);
  };
  if (file.size() < kHeaderBytes || std::memcmp(file.data(), kMagic, 4) != 0) {
    throw bad("not a gwnav checkpoint (no GWCK header)");
  }
  uint32_t version = 0, crc = 0;
  uint64_t size = 0;
  std::memcpy(&version, file.data() + 4, 4);
  std::memcpy(&size, file.data() + 8, 8);
  std::memcpy(&crc, file.data() + 16, 4);
  if (version != kFileVersion)
    throw bad("file version " + std::to_string(version) + ", expected 1");
  if (file.size() - kHeaderBytes != size) {
    throw bad("truncated or padded: payload is " + std::to_string(file.size() - kHeaderBytes) +
              " bytes, the header says " + std::to_string(size));
  }
  if (gw::deploy::Crc32(file.data() + kHeaderBytes, size) != crc) {
    throw bad("corrupt: the CRC-32 of the payload does not match");
  }
  ck::Checkpoint c;
  if (!c.ParseFromArray(file.data() + kHeaderBytes, static_cast<int>(size))) {
    throw bad("the payload does not parse as a checkpoint");
  }
  return c;
}

std::filesystem::path CheckpointPath(const std::filesystem::path& run_dir, int64_t updates) {
  char name[48];
  std::snprintf(name, sizeof name, "ckpt-%012lld.gwck", static_cast<long long>(updates));
  return run_dir / "checkpoints" / name;
}

std::vector<std::filesystem::path> ListCheckpoints(const std::filesystem::path& run_dir) {
  std::vector<std::filesystem::path> out;
  const std::filesystem::path folder = run_dir / "checkpoints";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("ckpt-", 0) == 0 && entry.path().extension() == ".gwck") {
      out.push_back(entry.path());
    }
  }
  std::sort(out.rbegin(), out.rend());
  return out;
}

NewestCheckpoint ReadNewestGoodCheckpoint(const std::filesystem::path& run_dir) {
  const std::vector<std::filesystem::path> all = ListCheckpoints(run_dir);
  if (all.empty()) throw CheckpointError(run_dir.string() + " holds no checkpoint");
  std::vector<std::string> refusals;
  for (const std::filesystem::path& file : all) {
    try {
      return {file, ReadCheckpointFile(file), refusals};
    } catch (const CheckpointError& e) {
      std::filesystem::path refused = file;
      refused += ".refused";
      std::error_code ec;
      std::filesystem::rename(file, refused, ec);
      refusals.push_back(std::string(e.what()) +
                         (ec ? " (could not rename it: " + ec.message() + ")"
                             : " (renamed to " + refused.filename().string() + ")"));
    }
  }
  std::string all_refusals;
  for (const std::string& r : refusals) all_refusals += (all_refusals.empty() ? "" : "; ") + r;
  throw CheckpointError("no checkpoint of " + run_dir.string() + " reads back: " + all_refusals);
}

void PruneCheckpoints(const std::filesystem::path& run_dir, int keep_last) {
  const std::vector<std::filesystem::path> all = ListCheckpoints(run_dir);
  for (size_t i = static_cast<size_t>(std::max(keep_last, 1)); i < all.size(); ++i) {
    std::filesystem::remove(all[i]);
  }
}

}  // namespace gw::learner
