// Config loading: every problem names file, line, column and field, and no misspelt field or
// out-of-range value passes. Expected messages are written out in full, as a user reads them.
#include "idl/config/config_loader.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "actor_worker/simulated/actor_worker_config.h"
#include "deploy/runtime/process_config.h"
#include "learner/learning/learner_config.h"
#include "manipulator_agent/manipulator_agent_config.h"
#include "tests/support/child_process.h"
#include "tracker/core/tracker_config.h"

namespace {

using gw::config::ConfigError;
using gw::config::LearnerConfig;

using gw::testing::ReadFile;

std::string DefaultText(const std::string& role) {
  return ReadFile(gw::deploy::DefaultConfigPath(role));
}

// 1-based line of the first line containing `needle`.
int LineOf(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find(needle) != std::string::npos) return n;
  }
  return -1;
}

// The problems a text produces as a learner config, or an empty list.
std::vector<std::string> LearnerProblems(const std::string& text) {
  LearnerConfig config;
  try {
    gw::config::ParseConfigText(text, "learner.pbtxt", &config, [&](auto& checker) {
      gw::learner::CheckLearnerConfig(config, checker);
    });
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "default config lacks '" << from << "'";
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(ConfigLoader, EveryDefaultConfigIsValid) {
  gw::config::LearnerConfig learner;
  gw::config::ActorWorkerConfig actor;
  gw::config::TrackerConfig tracker;
  gw::config::ManipulatorAgentConfig manipulator;
  EXPECT_NO_THROW(gw::config::LoadConfigFile(
      gw::deploy::DefaultConfigPath("learner"), &learner,
      [&](auto& c) { gw::learner::CheckLearnerConfig(learner, c); }));
  EXPECT_NO_THROW(gw::config::LoadConfigFile(
      gw::deploy::DefaultConfigPath("actor_worker"), &actor,
      [&](auto& c) { gw::actor::CheckActorWorkerConfig(actor, c); }));
  EXPECT_NO_THROW(gw::config::LoadConfigFile(
      gw::deploy::DefaultConfigPath("tracker"), &tracker,
      [&](auto& c) { gw::tracker::CheckTrackerConfig(tracker, c); }));
  EXPECT_NO_THROW(gw::config::LoadConfigFile(
      gw::deploy::DefaultConfigPath("manipulator_agent"), &manipulator,
      [&](auto& c) { gw::manipulator::CheckManipulatorAgentConfig(manipulator, c); }));
  EXPECT_EQ(learner.replay().capacity(), 1000000);
  EXPECT_EQ(learner.her().strategy(), gw::config::HerConfig::FUTURE);
  EXPECT_EQ(actor.task().max_episode_steps(), 300);
  EXPECT_DOUBLE_EQ(actor.sim().contact().friction_coefficient(), 0.1);
  EXPECT_DOUBLE_EQ(manipulator.limits().max_travel_mm(), 300);
}

TEST(ConfigLoader, OutOfRangeValueNamesFileLineColumnFieldAndValue) {
  const std::string text =
      Replace(DefaultText("learner"), "capacity: 1000000", "capacity: -5");
  const int line = LineOf(text, "capacity: -5");
  const auto problems = LearnerProblems(text);
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0],
            "learner.pbtxt:" + std::to_string(line) + ":3: replay.capacity must be > 0, got -5");
}

TEST(ConfigLoader, MisspeltFieldIsAnErrorWithItsLocation) {
  const std::string text = Replace(DefaultText("learner"), "  capacity: ", "  capacty: ");
  const int line = LineOf(text, "capacty:");
  const auto problems = LearnerProblems(text);
  ASSERT_EQ(problems.size(), 1u);
  // The parser points just past the unknown name: column 3 + strlen("capacty").
  EXPECT_EQ(problems[0], "learner.pbtxt:" + std::to_string(line) +
                             ":10: Message type \"gw.config.ReplayConfig\" has no field named "
                             "\"capacty\".");
}

TEST(ConfigLoader, SyntaxErrorNamesItsLocation) {
  const auto problems = LearnerProblems("replay {\n  capacity: 10\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(std::regex_match(problems[0], std::regex(R"(learner\.pbtxt:\d+:\d+: .+)")))
      << problems[0];
}

TEST(ConfigLoader, UnknownEnumValueIsAnError) {
  const std::string text = Replace(DefaultText("learner"), "strategy: FUTURE", "strategy: FUTUR");
  const int line = LineOf(text, "strategy: FUTUR");
  const auto problems = LearnerProblems(text);
  ASSERT_EQ(problems.size(), 1u);
  std::smatch where;
  ASSERT_TRUE(std::regex_search(problems[0], where, std::regex(R"(^learner\.pbtxt:(\d+):\d+: )")))
      << problems[0];
  // protobuf's tokenizer has read one token ahead when it reports a bad enum value, so the
  // location is the value's line or the next one.
  const int reported = std::stoi(where[1]);
  EXPECT_TRUE(reported == line || reported == line + 1) << problems[0];
  EXPECT_NE(problems[0].find("Unknown enumeration value of \"FUTUR\" for field \"strategy\""),
            std::string::npos)
      << problems[0];
}

TEST(ConfigLoader, DoubleBoundedRangeIsSpelledOut) {
  const std::string text = Replace(DefaultText("learner"), "domain_id: 0", "domain_id: 300");
  const int line = LineOf(text, "domain_id: 300");
  const auto problems = LearnerProblems(text);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "learner.pbtxt:" + std::to_string(line) +
                             ":3: dds.domain_id must be >= 0 and <= 232, got 300");
}

TEST(ConfigLoader, RepeatedElementIsCheckedAndLocated) {
  const std::string text = Replace(DefaultText("learner"), "hidden_units: [256, 256, 256]",
                                   "hidden_units: [256, 0, 256]");
  const int line = LineOf(text, "[256, 0, 256]");
  const auto problems = LearnerProblems(text);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "learner.pbtxt:" + std::to_string(line) +
                             ":3: actor.hidden_units[1] must be > 0, got 0");
}

TEST(ConfigLoader, AbsentFieldIsReportedAsNotSet) {
  const std::string text = Replace(DefaultText("learner"), "  batch_size: 256", "");
  const auto problems = LearnerProblems(text);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0],
            "learner.pbtxt: ddpg.batch_size must be > 0, got 0 (not set in the file)");
}

TEST(ConfigLoader, CrossFieldRuleIsLocatedAtTheDependentField) {
  const std::string text =
      Replace(DefaultText("learner"), "min_size_to_sample: 2560", "min_size_to_sample: 2000000");
  const int line = LineOf(text, "min_size_to_sample: 2000000");
  const auto problems = LearnerProblems(text);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "learner.pbtxt:" + std::to_string(line) +
                             ":3: replay.min_size_to_sample must not exceed replay.capacity "
                             "(1000000)");
}

TEST(ConfigLoader, AllProblemsAreReportedAtOnce) {
  std::string text = Replace(DefaultText("learner"), "capacity: 1000000", "capacity: -5");
  text = Replace(text, "polyak: 0.95", "polyak: 1.5");
  const auto problems = LearnerProblems(text);
  ASSERT_GE(problems.size(), 2u);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_NE(all.find("ddpg.polyak must be >= 0 and <= 1, got 1.5"), std::string::npos) << all;
  EXPECT_NE(all.find("replay.capacity must be > 0, got -5"), std::string::npos) << all;
}

TEST(ConfigLoader, MissingFileIsAClearError) {
  LearnerConfig config;
  try {
    gw::config::LoadConfigFile("/nonexistent/learner.pbtxt", &config);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/learner.pbtxt: cannot open config file");
  }
}

TEST(ProcessConfig, DomainFlagOverridesAndPrintConfigPrintsTheEffectiveConfig) {
  gw::deploy::CommandLine cli("learner", "test");
  gw::deploy::AddProcessFlags(cli, "learner");
  const char* argv[] = {"learner", "--domain", "42", "--print-config"};
  ASSERT_TRUE(cli.Parse(4, argv));
  LearnerConfig config;
  testing::internal::CaptureStdout();
  const auto action = gw::deploy::LoadProcessConfig(cli, "learner", &config);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(action, gw::deploy::ConfigAction::kPrinted);
  EXPECT_EQ(config.dds().domain_id(), 42);
  EXPECT_NE(printed.find("domain_id: 42"), std::string::npos) << printed;
  // The printed text is itself a valid config that loads to the same message.
  LearnerConfig reparsed;
  gw::config::ParseConfigText(printed, "printed", &reparsed);
  EXPECT_EQ(reparsed.SerializeAsString(), config.SerializeAsString());
}

TEST(ProcessConfig, DomainFlagOutOfRangeIsAUsageError) {
  gw::deploy::CommandLine cli("learner", "test");
  gw::deploy::AddProcessFlags(cli, "learner");
  const char* argv[] = {"learner", "--domain", "300"};
  ASSERT_TRUE(cli.Parse(3, argv));
  LearnerConfig config;
  try {
    gw::deploy::LoadProcessConfig(cli, "learner", &config);
    FAIL() << "no error";
  } catch (const gw::deploy::UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "--domain expects an integer in 0..232, got '300'");
  }
}

TEST(GwConfigTool, ExitCodesAndMessages) {
  const std::string bin = std::string(std::getenv("GWNAV_BIN_DIR")) + "/gw-config";
  const std::string dir = gw::testing::MakeTempDir("gw_config_test");
  const std::string bad = dir + "/bad.pbtxt";
  const std::string text =
      Replace(DefaultText("learner"), "capacity: 1000000", "capacity: -5");
  std::ofstream(bad) << text;
  {
    gw::testing::ChildProcess check({bin, "check", "learner", bad}, dir + "/out1.txt");
    EXPECT_EQ(check.WaitExit(std::chrono::seconds(20)), 2) << "a config error";
    EXPECT_NE(check.Output().find(bad + ":" + std::to_string(LineOf(text, "capacity: -5")) +
                                  ":3: replay.capacity must be > 0, got -5"),
              std::string::npos)
        << check.Output();
  }
  {
    gw::testing::ChildProcess check({bin, "check", "learner"}, dir + "/out2.txt");
    EXPECT_EQ(check.WaitExit(std::chrono::seconds(20)), 0) << check.Output();
  }
  {
    gw::testing::ChildProcess check({bin, "check", "lerner"}, dir + "/out3.txt");
    EXPECT_EQ(check.WaitExit(std::chrono::seconds(20)), 2);
    EXPECT_NE(check.Output().find("unknown role 'lerner'"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
