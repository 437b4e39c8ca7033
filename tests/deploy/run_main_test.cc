// RunMain: one set of exit codes and one error format for every executable.
#include "deploy/runtime/run_main.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "idl/config/config_loader.h"

namespace gw::deploy {
namespace {

int RunWith(std::vector<const char*> args, const std::function<int()>& body, std::string* err) {
  CommandLine cli("gw-test", "A test program.");
  cli.AddFlag("domain", "N", "a flag", "0");
  args.insert(args.begin(), "gw-test");
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const int code =
      RunMain(cli, static_cast<int>(args.size()), const_cast<char**>(args.data()), body);
  ::testing::internal::GetCapturedStdout();
  *err = ::testing::internal::GetCapturedStderr();
  return code;
}

TEST(RunMain, MapsEveryKindOfFailureToItsExitCode) {
  std::string err;
  EXPECT_EQ(RunWith(
                {}, [] { return 0; }, &err),
            kExitOk);
  EXPECT_EQ(RunWith(
                {"--help"}, [] { return 1; }, &err),
            kExitOk)
      << "--help does not run the body";

  EXPECT_EQ(RunWith(
                {"--domian", "3"}, [] { return 0; }, &err),
            kExitUsageError);
  EXPECT_EQ(err.rfind("gw-test: unknown flag --domian\n", 0), 0u) << err;
  EXPECT_NE(err.find("--domain N"), std::string::npos) << "the usage text follows: " << err;

  EXPECT_EQ(RunWith(
                {}, []() -> int { throw UsageError("give one of A or B"); }, &err),
            kExitUsageError);
  EXPECT_EQ(err.rfind("gw-test: give one of A or B\n", 0), 0u) << err;

  EXPECT_EQ(RunWith(
                {},
                []() -> int {
                  throw gw::config::ConfigError(
                      {"a.pbtxt:3:1: x must be > 0, got -1", "a.pbtxt:4:1: y is not set"});
                },
                &err),
            kExitUsageError);
  EXPECT_EQ(err,
            "gw-test: a.pbtxt:3:1: x must be > 0, got -1\ngw-test: a.pbtxt:4:1: y is not set\n");

  EXPECT_EQ(
      RunWith(
          {}, []() -> int { throw InputError("frames/: no image files in the folder"); }, &err),
      kExitUsageError);
  EXPECT_EQ(err, "gw-test: frames/: no image files in the folder\n") << "no usage text";

  EXPECT_EQ(RunWith(
                {}, []() -> int { throw std::runtime_error("cannot write out.csv"); }, &err),
            kExitRuntimeError);
  EXPECT_EQ(err, "gw-test: cannot write out.csv\n");

  EXPECT_EQ(RunWith(
                {}, [] { return 3; }, &err),
            3)
      << "the body's own code passes through";
}

}  // namespace
}  // namespace gw::deploy
