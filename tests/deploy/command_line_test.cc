#include "deploy/runtime/command_line.h"

#include <gtest/gtest.h>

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
    const char* argv[] = {"prog", "stray"};
    EXPECT_THROW(Parse(cli, argv), UsageError);
  }
  {
    CommandLine cli = Make();
    const char* argv[] = {"prog", "--verbose=1"};
    EXPECT_THROW(Parse(cli, argv), UsageError);
  }
}

TEST(CommandLine, PositionalArgumentsWhenAllowed) {
  CommandLine cli = Make();
  cli.AllowPositional("MODE");
  const char* argv[] = {"prog", "echo", "--domain", "3"};
  ASSERT_TRUE(Parse(cli, argv));
  ASSERT_EQ(cli.positional().size(), 1u);
  EXPECT_EQ(cli.positional()[0], "echo");
}

}  // namespace
