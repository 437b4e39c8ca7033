// The distributed actor-learner on loopback DDS, as processes: gw-learner and three gw-actor on a
// small config (liver model, 30-step episodes, small networks, evaluation every 6 episodes).
// One cluster goes through the scenarios in order:
//   1. episodes flow, weight versions grow and reach every actor, evaluation rounds finish;
//   2. an actor killed with SIGKILL is noticed as lost; restarted, it rejoins with the newest
//      weights;
//   3. malformed chunks (wrong dimensions, NaN) written by this test are refused and counted,
//      and the learner goes on; ActorControl pauses and resumes an actor and sets its noise;
//   4. the learner killed with SIGKILL and started with --resume continues from its last
//      checkpoint with the replay it held then, and the running actors reconnect by themselves.
// Beside it: an actor of another task is refused and named, and an actor starts no training
// episode while the learner's intake gate (gw/rl/IngestGate) is closed.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <regex>
#include <thread>
#include <vector>

#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"
#include "idl/config/task_fingerprint.h"
#include "idl/dds/participant.h"
#include "tests/support/child_process.h"

namespace {

using namespace std::chrono_literals;
namespace t = gw::testing;
namespace wire = gw::rl::v2;

std::string Source(const std::string& rel) {
  const char* s = std::getenv("GWNAV_SOURCE_DIR");
  return std::string(s ? s : ".") + "/" + rel;
}

template <class Pred>
bool Eventually(std::chrono::milliseconds timeout, Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return pred();
}

// Every number captured by `pattern` (one group) in `text`, in order.
std::vector<int64_t> AllMatches(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  std::vector<int64_t> numbers;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it) {
    numbers.push_back(std::stoll((*it)[1].str()));
  }
  return numbers;
}

// The last number captured by `pattern` (one group) in `text`; -1 if none.
int64_t LastMatch(const std::string& text, const std::string& pattern) {
  const std::vector<int64_t> numbers = AllMatches(text, pattern);
  return numbers.empty() ? -1 : numbers.back();
}

class DistributedTraining : public ::testing::Test {
 protected:
  static constexpr int kActors = 3;

  void SetUp() override {
    dir_ = t::MakeTempDir("distributed");
    run_ = dir_ + "/run";
    gw::config::LearnerConfig learner;
    gw::config::LoadConfigFile(Source("deploy/config/learner.pbtxt"), &learner);
    gw::config::ActorWorkerConfig actor;
    gw::config::LoadConfigFile(Source("deploy/config/actor_worker.pbtxt"), &actor);
    for (gw::config::TaskConfig* task : {learner.mutable_task(), actor.mutable_task()}) {
      task->set_max_episode_steps(30);
    }
    for (auto* net : {learner.mutable_actor(), learner.mutable_critic()}) {
      net->clear_hidden_units();
      net->add_hidden_units(32);
      net->add_hidden_units(32);
    }
    learner.mutable_ddpg()->set_batch_size(32);
    learner.mutable_replay()->set_capacity(50000);
    learner.mutable_replay()->set_min_size_to_sample(100);
    learner.mutable_rate_limiter()->set_samples_per_insert(4);
    learner.mutable_rate_limiter()->set_error_buffer(2000);
    learner.mutable_evaluation()->set_every_training_episodes(6);
    learner.mutable_evaluation()->set_episodes(6);
    learner.mutable_checkpoint()->set_every_s(2);
    learner.set_publish_weights_every_updates(5);
    learner.set_stats_period_s(0.25);
    actor.set_status_period_s(0.2);
    learner_task_fingerprint_ = gw::config::TaskFingerprint(learner.task());
    std::ofstream(dir_ + "/learner.pbtxt") << gw::config::ConfigToText(learner);
    std::ofstream(dir_ + "/actor.pbtxt") << gw::config::ConfigToText(actor);

    gw::dds::ParticipantOptions options;
    options.domain_id = static_cast<uint32_t>(t::TestDomain());
    options.name = "test-monitor";
    participant_ = std::make_unique<gw::dds::Participant>(options);
    stats_reader_.emplace(participant_->MakeReader<wire::TrainingStats>());
    status_reader_.emplace(participant_->MakeReader<wire::ActorStatus>());
  }

  std::unique_ptr<t::ChildProcess> StartLearner(bool resume, const std::string& log) {
    return std::make_unique<t::ChildProcess>(
        std::vector<std::string>{t::Executable("gw-learner"), "--config", dir_ + "/learner.pbtxt",
                                 "--domain", std::to_string(t::TestDomain()),
                                 resume ? "--resume" : "--run-dir", run_, "--progress-period-s",
                                 "1"},
        dir_ + "/" + log);
  }
  std::unique_ptr<t::ChildProcess> StartActor(int id, const std::string& log) {
    return std::make_unique<t::ChildProcess>(
        std::vector<std::string>{t::Executable("gw-actor"), "--config", dir_ + "/actor.pbtxt",
                                 "--domain", std::to_string(t::TestDomain()), "--actor-id",
                                 std::to_string(id)},
        dir_ + "/" + log);
  }
  void Poll() {
    while (auto s = stats_reader_->TakeNext()) stats_ = *s;
    while (auto s = status_reader_->TakeNext()) status_[s->actor_id()] = *s;
  }

  std::string dir_, run_;
  uint64_t learner_task_fingerprint_ = 0;
  std::unique_ptr<gw::dds::Participant> participant_;
  std::optional<gw::dds::Reader<wire::TrainingStats>> stats_reader_;
  std::optional<gw::dds::Reader<wire::ActorStatus>> status_reader_;
  wire::TrainingStats stats_;
  std::map<uint32_t, wire::ActorStatus> status_;
};

TEST_F(DistributedTraining, FlowFaultsAndResume) {
  // Actors first: they wait for a learner, keeping a few episodes.
  std::vector<std::unique_ptr<t::ChildProcess>> actors;
  for (int i = 0; i < kActors; ++i)
    actors.push_back(StartActor(i, "actor" + std::to_string(i) + ".log"));
  auto learner = StartLearner(false, "learner.log");

  // 1. Flow.
  ASSERT_TRUE(Eventually(90s,
                         [&] {
                           Poll();
                           return stats_.eval_round() >= 2 && stats_.policy_version() >= 5 &&
                                  stats_.live_actors() == 3;
                         }))
      << "stats: episodes " << stats_.episodes() << ", version " << stats_.policy_version()
      << ", rounds " << stats_.eval_round() << "\n"
      << learner->Output();
  const uint64_t version = stats_.policy_version();
  ASSERT_TRUE(Eventually(20s,
                         [&] {
                           Poll();
                           int reached = 0;
                           for (const auto& [id, s] : status_)
                             reached += s.policy_version() >= version;
                           return reached == kActors;
                         }))
      << "not every actor received policy version " << version;
  EXPECT_GT(stats_.replay_transitions(), 0u);
  EXPECT_NE(learner->Output().find("evaluation round 2: success"), std::string::npos);

  // 2. An actor killed without warning.
  actors[1]->Signal(SIGKILL);
  ASSERT_TRUE(actors[1]->WaitExit(5s).has_value());
  EXPECT_TRUE(learner->WaitForOutput("actor 1 lost", 10s)) << learner->Output();
  Poll();
  const uint64_t version_at_restart = stats_.policy_version();
  actors[1] = StartActor(1, "actor1-restarted.log");
  EXPECT_TRUE(Eventually(30s, [&] {
    Poll();
    return status_.count(1) && status_[1].uptime_s() < 30 &&
           status_[1].policy_version() >= version_at_restart &&
           status_[1].state() == wire::ACTOR_TRAINING;
  })) << "the restarted actor did not get the newest weights";

  // 3. Malformed chunks.
  Poll();
  const uint64_t rejected_before = stats_.chunks_rejected();
  {
    auto writer = participant_->MakeWriter<wire::EpisodeChunk>();
    ASSERT_TRUE(writer.WaitForMatchedReaders(1, 10s));
    wire::EpisodeChunk bad;
    bad.actor_id(77);
    bad.is_last(true);
    bad.outcome(wire::OUTCOME_SUCCESS);
    bad.task_fingerprint(learner_task_fingerprint_);  // of the right task, but malformed
    bad.observation_dim(3);                           // the task has 37
    bad.goal_dim(5);
    bad.action_dim(2);
    bad.num_steps(1);
    bad.desired_goal(std::vector<float>(5, 0.0f));
    bad.observation(std::vector<float>(3, 0.0f));
    bad.achieved_goal(std::vector<float>(5, 0.0f));
    bad.action(std::vector<float>(2, 0.0f));
    bad.final_observation(std::vector<float>(3, 0.0f));
    bad.final_achieved_goal(std::vector<float>(5, 0.0f));
    ASSERT_TRUE(writer.Write(bad));
    bad.actor_id(78);
    bad.observation_dim(37);
    bad.observation(std::vector<float>(37, 0.0f));
    bad.final_observation(std::vector<float>(37, 0.0f));
    bad.observation()[3] = std::nanf("");
    ASSERT_TRUE(writer.Write(bad));
    writer.WaitForAcknowledgments(5s);
  }
  EXPECT_TRUE(Eventually(10s,
                         [&] {
                           Poll();
                           return stats_.chunks_rejected() >= rejected_before + 2;
                         }))
      << "rejected " << stats_.chunks_rejected() << ", before " << rejected_before;
  EXPECT_NE(learner->Output().find("differ from the task's"), std::string::npos);
  EXPECT_NE(learner->Output().find("non-finite values"), std::string::npos);
  const uint64_t updates = stats_.updates();
  EXPECT_TRUE(Eventually(10s, [&] {
    Poll();
    return stats_.updates() > updates;
  })) << "the learner stopped updating";

  // ActorControl: pause, noise scale, resume, each seen in the actor's heartbeat.
  {
    auto control = participant_->MakeWriter<wire::ActorControl>();
    ASSERT_TRUE(control.WaitForMatchedReaders(kActors, 10s));
    uint64_t seq = 1;
    auto command = [&](wire::ControlCommand what, float noise) {
      wire::ActorControl c;
      c.actor_id(2);
      c.command_seq(seq++);
      c.command(what);
      c.noise_scale(noise);
      ASSERT_TRUE(control.Write(c));
    };
    command(wire::CONTROL_PAUSE, 0);
    EXPECT_TRUE(Eventually(20s, [&] {
      Poll();
      return status_[2].state() == wire::ACTOR_PAUSED;
    })) << "actor 2 did not pause";
    command(wire::CONTROL_SET_NOISE, 0.5f);
    command(wire::CONTROL_RESUME, 0);
    EXPECT_TRUE(Eventually(20s, [&] {
      Poll();
      return status_[2].state() != wire::ACTOR_PAUSED && status_[2].noise_scale() == 0.5f;
    })) << "actor 2 did not resume with noise scale 0.5";
  }

  // 4. The learner killed without warning, then resumed.
  // The line comes once the checkpoint is on disk (it is written in the background).
  ASSERT_TRUE(learner->WaitForOutput(" holds replay ", 20s));
  learner->Signal(SIGKILL);
  ASSERT_TRUE(learner->WaitExit(5s).has_value());
  const int64_t replay_at_checkpoint =
      LastMatch(learner->Output(), " holds replay ([0-9]+) transitions");
  const int64_t episodes_before = LastMatch(learner->Output(), "env steps ([0-9]+) ");
  ASSERT_GT(replay_at_checkpoint, 0);
  learner = StartLearner(true, "learner-resumed.log");
  ASSERT_TRUE(learner->WaitForOutput("resumed at", 30s)) << learner->Output();
  EXPECT_EQ(LastMatch(learner->Output(), "replay ([0-9]+) transitions"), replay_at_checkpoint)
      << learner->Output();
  Poll();
  EXPECT_TRUE(Eventually(60s,
                         [&] {
                           Poll();
                           return stats_.live_actors() == 3 &&
                                  static_cast<int64_t>(stats_.env_steps()) > episodes_before &&
                                  stats_.replay_transitions() >
                                      static_cast<uint64_t>(replay_at_checkpoint);
                         }))
      << "the actors did not reconnect\n"
      << learner->Output();
  EXPECT_TRUE(Eventually(60s, [&] {
    return LastMatch(learner->Output(), "evaluation round ([0-9]+): success") > 0;
  })) << "the success curve did not continue";

  // A clean stop: ActorControl STOP for one actor, SIGTERM for the others and the learner
  // (its final checkpoint); each exits 0.
  {
    auto control = participant_->MakeWriter<wire::ActorControl>();
    ASSERT_TRUE(control.WaitForMatchedReaders(kActors, 10s));
    wire::ActorControl stop;
    stop.actor_id(2);
    stop.command_seq(100);
    stop.command(wire::CONTROL_STOP);
    ASSERT_TRUE(control.Write(stop));
    EXPECT_EQ(actors[2]->WaitExit(30s), 0) << actors[2]->Output();
    EXPECT_NE(actors[2]->Output().find("stop commanded"), std::string::npos);
  }
  for (auto& a : actors) a->Signal(SIGTERM);
  for (auto& a : actors) EXPECT_EQ(a->WaitExit(30s), 0) << a->Output();
  learner->Signal(SIGTERM);
  EXPECT_EQ(learner->WaitExit(60s), 0) << learner->Output();
  EXPECT_TRUE(std::filesystem::exists(run_ + "/policy.onnx"));
  EXPECT_TRUE(std::filesystem::exists(run_ + "/learning_curve.png"));
}

// An actor whose task config differs from the learner's (here: a 20 mm success radius against
// 15 mm, which would make its outcomes and the learner's HER rewards disagree) is told apart
// by the task fingerprint: the learner logs the field that differs, refuses and counts every
// chunk of it and gives it no evaluation episodes; the actor refuses the learner's weights. An
// actor of the same task trains on beside it.
TEST_F(DistributedTraining, AnActorOfAnotherTaskIsRefusedAndNamed) {
  gw::config::ActorWorkerConfig other;
  gw::config::LoadConfigFile(dir_ + "/actor.pbtxt", &other);
  ASSERT_EQ(other.task().success_radius_mm(), 15.0) << "the default this test reads as 15";
  other.mutable_task()->set_success_radius_mm(20);
  std::ofstream(dir_ + "/other_task_actor.pbtxt") << gw::config::ConfigToText(other);

  auto eval_reader = participant_->MakeReader<wire::EvalResult>();
  auto same = StartActor(0, "same_task_actor.log");
  auto different = std::make_unique<t::ChildProcess>(
      std::vector<std::string>{t::Executable("gw-actor"), "--config",
                               dir_ + "/other_task_actor.pbtxt", "--domain",
                               std::to_string(t::TestDomain()), "--actor-id", "1"},
      dir_ + "/other_task_actor.log");
  auto learner = StartLearner(false, "learner.log");

  EXPECT_TRUE(Eventually(60s, [&] {
    return learner->Output().find("success_radius_mm: 15 -> 20") != std::string::npos;
  })) << learner->Output();
  EXPECT_NE(learner->Output().find("actor 1 (pid"), std::string::npos) << learner->Output();
  ASSERT_TRUE(Eventually(60s, [&] {
    Poll();
    return stats_.chunks_rejected() >= 1 && stats_.episodes() >= 3 && stats_.eval_round() >= 1;
  })) << learner->Output();
  EXPECT_NE(learner->Output().find("is not the learner's"), std::string::npos);
  EXPECT_TRUE(Eventually(30s, [&] {
    return different->Output().find("the learner runs another task") != std::string::npos;
  })) << different->Output();
  EXPECT_EQ(different->Output().find("first policy weights"), std::string::npos)
      << "the actor of another task took the learner's weights";
  // Every evaluation episode went to the actor of the same task.
  std::map<uint32_t, int> results_by_actor;
  while (auto r = eval_reader.TakeNext()) ++results_by_actor[r->actor_id()];
  EXPECT_GE(results_by_actor[0], 6);
  EXPECT_EQ(results_by_actor.count(1), 0u);

  for (auto* p : {same.get(), different.get(), learner.get()}) p->Signal(SIGTERM);
  EXPECT_EQ(same->WaitExit(30s), 0) << same->Output();
  EXPECT_EQ(different->WaitExit(30s), 0) << different->Output();
  EXPECT_EQ(learner->WaitExit(60s), 0) << learner->Output();
}

// The learner's side of the intake gate: a learner whose rate limiter lets in far fewer
// transitions than two actors make (1,000 sampled per inserted one) closes gw/rl/IngestGate once
// 16 episodes wait (twice the floor of 8 actors), opens it again at 8, and says so in its log.
TEST_F(DistributedTraining, ASlowLearnerClosesItsIntakeAndOpensItAgain) {
  gw::config::LearnerConfig slow;
  gw::config::LoadConfigFile(dir_ + "/learner.pbtxt", &slow);
  slow.mutable_rate_limiter()->set_samples_per_insert(1000);
  std::ofstream(dir_ + "/slow_learner.pbtxt") << gw::config::ConfigToText(slow);
  auto gates = participant_->MakeReader<wire::IngestGate>();
  auto learner = std::make_unique<t::ChildProcess>(
      std::vector<std::string>{
          t::Executable("gw-learner"), "--config", dir_ + "/slow_learner.pbtxt", "--domain",
          std::to_string(t::TestDomain()), "--run-dir", run_, "--progress-period-s", "1"},
      dir_ + "/slow_learner.log");
  std::vector<std::unique_ptr<t::ChildProcess>> actors;
  for (int i = 0; i < 2; ++i)
    actors.push_back(StartActor(i, "slow_learner_actor" + std::to_string(i) + ".log"));

  std::vector<wire::IngestGate> seen;
  auto closed_then_open = [&] {
    while (auto g = gates.TakeNext()) seen.push_back(*g);
    for (size_t i = 0; i < seen.size(); ++i) {
      if (seen[i].open()) continue;
      for (size_t j = i + 1; j < seen.size(); ++j)
        if (seen[j].open()) return true;
    }
    return false;
  };
  ASSERT_TRUE(Eventually(90s, closed_then_open)) << seen.size() << " gate samples\n"
                                                 << learner->Output();
  for (size_t i = 0; i < seen.size(); ++i) {
    const wire::IngestGate& g = seen[i];
    EXPECT_EQ(g.close_at_episodes(), 16u);
    EXPECT_EQ(g.open_at_episodes(), 8u);
    if (i > 0) EXPECT_GT(g.gate_seq(), seen[i - 1].gate_seq());
    // Published on the change: closed at 16 or more waiting, open again at 8 or fewer.
    if (!g.open()) EXPECT_GE(g.waiting_episodes(), 16u) << "sample " << i;
    if (g.open()) EXPECT_LE(g.waiting_episodes(), 8u) << "sample " << i;
  }
  // Each progress line counts the closings of its own period.
  auto closings = [&] {
    const std::vector<int64_t> n = AllMatches(learner->Output(), "intake closed ([0-9]+) times");
    return std::accumulate(n.begin(), n.end(), int64_t{0});
  };
  EXPECT_TRUE(Eventually(10s, [&] { return closings() >= 1; })) << learner->Output();

  for (auto& a : actors) a->Signal(SIGTERM);
  learner->Signal(SIGTERM);
  for (auto& a : actors) EXPECT_EQ(a->WaitExit(30s), 0) << a->Output();
  EXPECT_EQ(learner->WaitExit(60s), 0) << learner->Output();
}

// The learner's intake gate, with this test as the learner: while gw/rl/IngestGate is closed an
// actor starts no training episode (no chunk arrives), once it opens chunks flow again, and the
// actor's stop line says how long it waited.
TEST_F(DistributedTraining, AnActorStartsNoTrainingEpisodeWhileTheIntakeIsClosed) {
  auto gate = participant_->MakeWriter<wire::IngestGate>();
  auto chunks = participant_->MakeReader<wire::EpisodeChunk>();
  uint64_t gate_seq = 0;
  auto set_gate = [&](bool open) {
    wire::IngestGate g;
    g.open(open);
    g.gate_seq(++gate_seq);
    ASSERT_TRUE(gate.Write(g));
  };
  set_gate(false);  // before the actor exists: transient-local, it gets it on matching
  auto actor = StartActor(0, "gated_actor.log");
  ASSERT_TRUE(gate.WaitForMatchedReaders(1, 20s)) << actor->Output();
  ASSERT_TRUE(chunks.WaitForMatchedWriters(1, 20s)) << actor->Output();
  auto count_chunks = [&] {
    int n = 0;
    while (chunks.TakeNext()) ++n;
    return n;
  };
  // What was under way when the gate closed (the episode being run, chunks DDS still held) is
  // finished and delivered: take chunks until none has come for a second.
  auto drain_until_quiet = [&] {
    auto quiet_since = std::chrono::steady_clock::now();
    const auto deadline = quiet_since + 20s;
    while (std::chrono::steady_clock::now() - quiet_since < 1s &&
           std::chrono::steady_clock::now() < deadline) {
      if (count_chunks() > 0) quiet_since = std::chrono::steady_clock::now();
      std::this_thread::sleep_for(20ms);
    }
  };
  drain_until_quiet();
  std::this_thread::sleep_for(4s);
  EXPECT_EQ(count_chunks(), 0) << "chunks arrived while the intake was closed\n" << actor->Output();

  set_gate(true);
  int arrived = 0;
  EXPECT_TRUE(Eventually(20s,
                         [&] {
                           arrived += count_chunks();
                           return arrived >= 5;
                         }))
      << "no chunks after the intake opened\n"
      << actor->Output();

  set_gate(false);
  drain_until_quiet();
  std::this_thread::sleep_for(3s);
  EXPECT_EQ(count_chunks(), 0) << "chunks arrived after the intake closed again";

  actor->Signal(SIGTERM);
  EXPECT_EQ(actor->WaitExit(30s), 0) << actor->Output();
  const std::string out = actor->Output();
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(out, m, std::regex("; ([0-9.]+) s waiting for the learner's intake")))
      << out;
  EXPECT_GE(std::stod(m[1].str()), 6.0) << out;  // closed for 9 s or more in all
}

}  // namespace
