#include "deploy/runtime/logging.h"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <regex>

#include "deploy/runtime/command_line.h"

namespace {

TEST(Logging, EveryLineHasTimeRoleIdAndLevel) {
  gw::deploy::InitLogging("actor_worker", 3, "info");
  testing::internal::CaptureStderr();
  spdlog::info("weights version {} received", 7);
  spdlog::debug("not shown at info");
  spdlog::default_logger()->flush();
  const std::string line = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(std::regex_match(
      line, std::regex(R"(\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}\] \[actor_worker:3\] )"
                       R"(\[info\] weights version 7 received\n)")))
      << line;
}

TEST(Logging, UnknownLevelIsAUsageError) {
  EXPECT_THROW(gw::deploy::InitLogging("test", 1, "loud"), gw::deploy::UsageError);
  EXPECT_NO_THROW(gw::deploy::InitLogging("test", 1, "debug"));
  EXPECT_NO_THROW(gw::deploy::InitLogging("test", -1, "off"));
}

}  // namespace
