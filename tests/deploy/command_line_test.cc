#include "deploy/runtime/command_line.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using gw::deploy::CommandLine;
using gw::deploy::UsageError;

CommandLine Make() {
  CommandLine cli("prog", "summary");
  cli.AddFlag("domain", "N", "domain", "0");
  cli.AddFlag("name", "NAME", "name");
  cli.AddSwitch("verbose", "more output");
  return cli;
}

std::string UsageErrorOf(CommandLine& cli, std::vector<const char*> argv) {
  try {
    cli.Parse(static_cast<int>(argv.size()), argv.data());
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(parsed)";
}

template <size_t N>
bool Parse(CommandLine& cli, const char* (&argv)[N]) {
  return cli.Parse(static_cast<int>(N), argv);
}

TEST(CommandLine, ParsesSpaceAndEqualsFormsAndSwitches) {
  CommandLine cli = Make();
  const char* argv[] = {"prog", "--domain", "7", "--name=x", "--verbose"};
  ASSERT_TRUE(Parse(cli, argv));
  EXPECT_EQ(cli.GetInt("domain", 0, 232), 7);
  EXPECT_EQ(cli.Get("name"), "x");
  EXPECT_TRUE(cli.GetSwitch("verbose"));
}

TEST(CommandLine, DefaultsApplyWhenAbsent) {
  CommandLine cli = Make();
  const char* argv[] = {"prog"};
  ASSERT_TRUE(Parse(cli, argv));
  EXPECT_EQ(cli.GetInt("domain", 0, 232), 0);
  EXPECT_FALSE(cli.IsSet("domain"));
  EXPECT_FALSE(cli.GetSwitch("verbose"));
}

TEST(CommandLine, HelpReturnsFalseAndUsageListsFlags) {
  CommandLine cli = Make();
  const char* argv[] = {"prog", "--help"};
  EXPECT_FALSE(Parse(cli, argv));
  EXPECT_NE(cli.Usage().find("--domain N"), std::string::npos);
  EXPECT_NE(cli.Usage().find("(default: 0)"), std::string::npos);
}

TEST(CommandLine, ErrorsNameTheFlagAndTheExpectation) {
  {
    CommandLine cli = Make();
    const char* argv[] = {"prog", "--domian", "3"};
    try {
      Parse(cli, argv);
      FAIL();
    } catch (const UsageError& e) {
      EXPECT_STREQ(e.what(), "unknown flag --domian");
    }
  }
  {
    CommandLine cli = Make();
    const char* argv[] = {"prog", "--domain"};
    try {
      Parse(cli, argv);
      FAIL();
    } catch (const UsageError& e) {
      EXPECT_STREQ(e.what(), "--domain expects N");
    }
  }
  {
    CommandLine cli = Make();
    const char* argv[] = {"prog", "--domain", "7x"};
    ASSERT_TRUE(Parse(cli, argv));
    try {
      cli.GetInt("domain", 0, 232);
      FAIL();
    } catch (const UsageError& e) {
      EXPECT_STREQ(e.what(), "--domain expects an integer in 0..232, got '7x'");
    }
  }
  {
    CommandLine cli = Make();
    EXPECT_EQ(UsageErrorOf(cli, {"prog", "stray"}), "unexpected argument 'stray'");
  }
  {
    CommandLine cli = Make();
    EXPECT_EQ(UsageErrorOf(cli, {"prog", "--verbose=1"}), "--verbose takes no value");
  }
}

TEST(CommandLine, PositionalArgumentsWhenAllowed) {
  CommandLine cli = Make();
  cli.AllowPositional("MODE", "what to do");
  const char* argv[] = {"prog", "echo", "--domain", "3", "again"};
  ASSERT_TRUE(Parse(cli, argv));
  EXPECT_EQ(cli.positional(), (std::vector<std::string>{"echo", "again"}));
  EXPECT_EQ(cli.GetInt("domain", 0, 232), 3);
}

TEST(CommandLine, TheLastOfARepeatedFlagCounts) {
  CommandLine cli = Make();
  const char* argv[] = {"prog", "--domain", "3", "--domain=9"};
  ASSERT_TRUE(Parse(cli, argv));
  EXPECT_EQ(cli.GetInt("domain", 0, 232), 9);
}

// A program with two subcommands, each with a flag of its own, as gw-sim has.
CommandLine MakeWithSubcommands() {
  CommandLine cli = Make();
  cli.AddSubcommand("run", "runs").AddFlag("steps", "N", "control steps", "300");
  CommandLine& sweep = cli.AddSubcommand("sweep", "sweeps");
  sweep.AddFlag("push-mm", "MM", "push", "60");
  sweep.AllowPositional("ANGLE", "angles");
  return cli;
}

TEST(CommandLine, SubcommandsHaveTheirOwnFlagsAndSeeTheProgramsFlags) {
  CommandLine cli = MakeWithSubcommands();
  const char* argv[] = {"prog", "--domain", "4", "sweep", "--push-mm=40", "--verbose", "30"};
  ASSERT_TRUE(Parse(cli, argv));
  EXPECT_EQ(cli.subcommand(), "sweep");
  const CommandLine& sweep = cli.chosen();
  EXPECT_EQ(sweep.GetInt("push-mm", 1, 400), 40);
  EXPECT_EQ(sweep.GetInt("domain", 0, 232), 4);  // the program's flag, given before "sweep"
  EXPECT_TRUE(sweep.GetSwitch("verbose"));       // and after it
  EXPECT_EQ(sweep.positional(), std::vector<std::string>{"30"});
  EXPECT_THROW(cli.Get("push-mm"), std::logic_error);  // the program does not see sweep's flags
}

TEST(CommandLine, SubcommandDefaultsApplyWhenAbsent) {
  CommandLine cli = MakeWithSubcommands();
  const char* argv[] = {"prog", "run"};
  ASSERT_TRUE(Parse(cli, argv));
  EXPECT_EQ(cli.subcommand(), "run");
  EXPECT_EQ(cli.chosen().GetInt("steps", 1, 1000), 300);
  EXPECT_FALSE(cli.chosen().IsSet("steps"));
}

TEST(CommandLine, SubcommandMistakesAreNamed) {
  {
    CommandLine cli = MakeWithSubcommands();
    EXPECT_EQ(UsageErrorOf(cli, {"prog"}), "expected a command: run, sweep");
  }
  {
    CommandLine cli = MakeWithSubcommands();
    EXPECT_EQ(UsageErrorOf(cli, {"prog", "swep"}), "unknown command 'swep' (expected run, sweep)");
  }
  {
    CommandLine cli = MakeWithSubcommands();
    EXPECT_EQ(UsageErrorOf(cli, {"prog", "run", "--push-mm", "3"}),
              "unknown flag --push-mm (a flag of 'prog sweep')");
  }
  {
    CommandLine cli = MakeWithSubcommands();
    EXPECT_EQ(UsageErrorOf(cli, {"prog", "--steps=3", "run"}),
              "unknown flag --steps (a flag of 'prog run')");
  }
  {
    CommandLine cli = MakeWithSubcommands();
    EXPECT_EQ(UsageErrorOf(cli, {"prog", "run", "stray"}), "unexpected argument 'stray'");
  }
  {
    CommandLine cli = MakeWithSubcommands();
    EXPECT_EQ(UsageErrorOf(cli, {"prog", "run", "--steps"}), "--steps expects N");
  }
  {
    CommandLine cli = MakeWithSubcommands();
    EXPECT_EQ(UsageErrorOf(cli, {"prog", "run", "--verbose=yes"}), "--verbose takes no value");
  }
}

TEST(CommandLine, HelpAfterASubcommandIsThatSubcommandsHelp) {
  CommandLine cli = MakeWithSubcommands();
  const char* argv[] = {"prog", "sweep", "--help"};
  EXPECT_FALSE(Parse(cli, argv));
  const std::string usage = cli.Usage();
  EXPECT_NE(usage.find("prog sweep"), std::string::npos) << usage;
  EXPECT_NE(usage.find("--push-mm MM"), std::string::npos) << usage;
  EXPECT_EQ(usage.find("--steps"), std::string::npos) << usage;

  CommandLine top = MakeWithSubcommands();
  const char* top_argv[] = {"prog", "--help"};
  EXPECT_FALSE(Parse(top, top_argv));
  EXPECT_NE(top.Usage().find("sweep"), std::string::npos) << top.Usage();
  EXPECT_NE(top.Usage().find("--domain N"), std::string::npos) << top.Usage();
}

}  // namespace

namespace {

TEST(CommaList, SplitsTrimsAndRefusesEmptyEntries) {
  std::vector<std::string> items;
  ASSERT_TRUE(gw::deploy::SplitCommaList("a, b ,\tc", &items));
  EXPECT_EQ(items, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_TRUE(gw::deploy::SplitCommaList("  ", &items));
  EXPECT_TRUE(items.empty());
  EXPECT_FALSE(gw::deploy::SplitCommaList("a,,b", &items));
  EXPECT_FALSE(gw::deploy::SplitCommaList("a,", &items));
  EXPECT_FALSE(gw::deploy::SplitCommaList(",a", &items));
}

TEST(CommaList, AListFlagNamesItselfWhenAnEntryIsEmpty) {
  CommandLine cli = Make();
  const char* argv[] = {"prog", "--name", "x, y"};
  ASSERT_TRUE(Parse(cli, argv));
  EXPECT_EQ(cli.GetList("name"), (std::vector<std::string>{"x", "y"}));
  CommandLine bad = Make();
  const char* bad_argv[] = {"prog", "--name", "x,,y"};
  ASSERT_TRUE(Parse(bad, bad_argv));
  try {
    bad.GetList("name");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "--name expects A,B,... without empty entries, got 'x,,y'");
  }
}

}  // namespace
