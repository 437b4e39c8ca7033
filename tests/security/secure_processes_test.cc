// The real processes on the secure profile, each with its role's certificate from a PKI folder
// of deploy/pki.sh: what a user starts with --security must work, every topic of every role
// included (a grant that misses one, or a protection kind Fast DDS cannot decode, shows here and
// nowhere else).
//  - gw-learner and gw-actor train: the learner counts the actor live (its ActorStatus arrives),
//    takes its episodes, and a monitor-role reader sees both on TrainingStats and ActorStatus.
//  - deploy/testbench.sh up --security runs the twin, tracker, manipulator and testbench to the
//    end with a pushing policy and leaves its report.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "actor_worker/task/evaluation_report.h"
#include "actor_worker/testbench/bench_targets.h"
#include "idl/dds/participant.h"
#include "sim_core/anatomy/vessel_file.h"
#include "tests/security/pki_script.h"
#include "tests/support/child_process.h"
#include "tests/support/edited_config.h"
#include "tests/support/push_policy.h"
#include "tests/support/test_participant.h"

namespace {

namespace t = gw::testing;
namespace rl = gw::rl::v2;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

using t::ReadFile;
using t::SourceDir;

class SecureProcesses : public ::testing::Test {
 protected:
  SecureProcesses() : dir_(t::MakeTempDir("secure_processes")), pki_(dir_ + "/pki") {
    EXPECT_EQ(t::RunPki("create --out " + pki_, dir_ + "/pki.log"), 0)
        << ReadFile(dir_ + "/pki.log");
  }
  std::vector<std::string> SecureFlags() const {
    return {"--domain", std::to_string(t::TestDomain()), "--transport", "secure", "--security-dir",
            pki_};
  }

  std::string dir_, pki_;
};

TEST_F(SecureProcesses, LearnerAndActorTrainAndAMonitorReadsThem) {
  std::vector<std::string> learner = {t::Executable("gw-learner"), "--run-dir", dir_ + "/run",
                                      "--progress-period-s", "1"};
  std::vector<std::string> actor = {t::Executable("gw-actor"), "--actor-id", "0"};
  for (auto* argv : {&learner, &actor}) {
    const auto flags = SecureFlags();
    argv->insert(argv->end(), flags.begin(), flags.end());
  }
  t::ChildProcess learner_process(learner, dir_ + "/learner.log");
  t::ChildProcess actor_process(actor, dir_ + "/actor.log");

  gw::dds::ParticipantOptions options = t::TestParticipantOptions("secure_processes_monitor");
  options.profile = "secure";
  options.role = "monitor";
  options.security_dir = pki_;
  gw::dds::Participant monitor(options);
  auto stats = monitor.MakeReader<rl::TrainingStats>();
  auto statuses = monitor.MakeReader<rl::ActorStatus>();

  rl::TrainingStats last;
  bool actor_seen = false;
  const auto deadline = Clock::now() + 90s;
  while (Clock::now() < deadline && !(last.live_actors() == 1 && last.env_steps() > 2000 &&
                                      last.updates() > 0 && actor_seen)) {
    if (auto s = stats.WaitTakeNext(100ms)) last = *s;
    while (auto s = statuses.TakeNext()) actor_seen = actor_seen || s->actor_id() == 0;
  }
  EXPECT_EQ(last.live_actors(), 1u) << "the learner does not see the actor\n"
                                    << learner_process.Output();
  EXPECT_GT(last.env_steps(), 2000u) << learner_process.Output();
  EXPECT_GT(last.updates(), 0u);
  EXPECT_TRUE(actor_seen) << "the monitor reads no ActorStatus";
  EXPECT_EQ(learner_process.Output().find("Error decoding"), std::string::npos)
      << learner_process.Output();
  actor_process.Signal(SIGTERM);
  EXPECT_EQ(actor_process.WaitExit(30s), 0) << actor_process.Output();
  learner_process.Signal(SIGTERM);
  EXPECT_EQ(learner_process.WaitExit(60s), 0) << learner_process.Output();
}

TEST_F(SecureProcesses, TestbenchScriptRunsTheTwinLoopToItsReport) {
  const std::string policy = t::WritePushPolicy(dir_);
  t::WriteDefaultConfigWith("actor_worker", "max_episode_steps: 300", "max_episode_steps: 20",
                            dir_ + "/actor.pbtxt");
  const gw::sim::VesselTree vessel = gw::sim::LoadVessel("porcine_liver_v2");
  gw::actor::WriteTargetsCsv(gw::actor::DrawEvaluationTargets(vessel, 1, 5), vessel,
                             dir_ + "/targets.csv");
  const std::string run = dir_ + "/run";
  t::ChildProcess up({"/bin/bash", SourceDir() + "/deploy/testbench.sh", "up", "--security", pki_,
                      "--twin", "ideal", "--policy", policy, "--targets", dir_ + "/targets.csv",
                      "--actor-config", dir_ + "/actor.pbtxt", "--domain",
                      std::to_string(t::TestDomain()), "--run-dir", run, "--videos", "none"},
                     dir_ + "/up.log");
  const std::optional<int> rc = up.WaitExit(150s);
  ASSERT_TRUE(rc.has_value()) << up.Output();
  ASSERT_EQ(*rc, 0) << up.Output() << ReadFile(run + "/logs/testbench.log");
  EXPECT_NE(up.Output().find("(secure)"), std::string::npos) << up.Output();
  // Three episodes judged, one per target: commands, tracking and state all flowed. An attempt
  // the bench ended (a tracking loss on a loaded machine) is a row of its own, "bench_error",
  // and the testbench tries that target again; it judged a fresh-clone run's 3 targets in 4 rows.
  const std::string episodes = ReadFile(run + "/eval/episodes.csv");
  std::istringstream lines(episodes);
  std::string line;
  ASSERT_TRUE(std::getline(lines, line)) << "no episodes.csv";
  ASSERT_EQ(line.rfind("episode,main_branch,target_branch,target_x_mm,target_y_mm,target_z_mm,"
                       "outcome,",
                       0),
            0u)
      << line;
  int judged = 0, ended_by_bench = 0;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string outcome;
    for (int column = 0; column <= 6; ++column) std::getline(fields, outcome, ',');
    (outcome == "bench_error" ? ended_by_bench : judged) += 1;
  }
  EXPECT_EQ(judged, 3) << episodes;
  EXPECT_LE(ended_by_bench, 6) << episodes;  // at most 2 retries per target (3 attempts)
  for (const char* log : {"twin", "tracker", "manipulator", "testbench"}) {
    EXPECT_EQ(ReadFile(run + "/logs/" + log + ".log").find("SECURITY"), std::string::npos)
        << log << ": " << ReadFile(run + "/logs/" + log + ".log");
  }
}

}  // namespace
