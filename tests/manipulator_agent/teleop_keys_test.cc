// gw-teleop's keys from the bytes a terminal sends, arrow escape sequences split across reads
// included, and gw-teleop refusing to run without a terminal.
#include "manipulator_agent/node/teleop_keys.h"

#include <gtest/gtest.h>

#include "tests/support/child_process.h"

namespace gw::manipulator {
namespace {

using namespace std::chrono_literals;

TEST(TeleopKeys, LettersArrowsAndUnknownBytes) {
  std::string rest;
  const auto keys = ParseTeleopKeys("w\x1b[Bx e r h g q", &rest);
  const std::vector<TeleopKey> expected = {
      TeleopKey::kInsert, TeleopKey::kRetract,    TeleopKey::kStop, TeleopKey::kEstop,
      TeleopKey::kStop,   TeleopKey::kResetEstop, TeleopKey::kStop, TeleopKey::kHome,
      TeleopKey::kStop,   TeleopKey::kRelease,    TeleopKey::kStop, TeleopKey::kQuit};
  EXPECT_EQ(keys, expected);
  EXPECT_TRUE(rest.empty());
  EXPECT_EQ(ParseTeleopKeys("\x03", &rest), std::vector<TeleopKey>{TeleopKey::kQuit});
}

TEST(TeleopKeys, AnArrowSplitAcrossReads) {
  std::string rest;
  EXPECT_TRUE(ParseTeleopKeys("\x1b[", &rest).empty());
  EXPECT_EQ(rest, "\x1b[");
  EXPECT_EQ(ParseTeleopKeys("C", &rest), std::vector<TeleopKey>{TeleopKey::kRotatePlus});
  EXPECT_EQ(ParseTeleopKeys("\x1b[D", &rest), std::vector<TeleopKey>{TeleopKey::kRotateMinus});
}

TEST(GwTeleop, NeedsATerminal) {
  const std::string dir = gw::testing::MakeTempDir("gw_teleop");
  gw::testing::ChildProcess teleop({gw::testing::ExecutableDir() + "/gw-teleop", "--domain",
                                    std::to_string(gw::testing::TestDomain())},
                                   dir + "/teleop.log");
  EXPECT_EQ(teleop.WaitExit(20s), 2);
  EXPECT_NE(teleop.Output().find("needs a terminal"), std::string::npos) << teleop.Output();
}

}  // namespace
}  // namespace gw::manipulator
