// SIGTERM and SIGINT stop a process cleanly: exit code 0 and every shared-memory file its
// participant created in /dev/shm removed. (A process killed without a handler leaves about 8
// files per participant behind, and 2.9.1 cannot reconnect through them.)
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <set>

#include "tests/support/child_process.h"

namespace {

using namespace std::chrono_literals;
namespace t = gw::testing;

std::set<std::string> ShmFiles() {
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm")) {
    files.insert(entry.path().filename().string());
  }
  return files;
}

std::set<std::string> Minus(const std::set<std::string>& a, const std::set<std::string>& b) {
  std::set<std::string> out;
  for (const auto& x : a) {
    if (!b.count(x)) out.insert(x);
  }
  return out;
}

void ExpectCleanStop(const std::string& transport, int signal_number, bool expect_shm) {
  const std::string dir = t::MakeTempDir("clean_shutdown");
  const auto before = ShmFiles();
  t::ChildProcess peer({t::ExecutableDir() + "/gw-wire-peer", "echo", "--domain",
                        std::to_string(t::TestDomain()), "--transport", transport, "--seconds",
                        "60"},
                       dir + "/peer.txt");
  ASSERT_TRUE(peer.WaitForOutput("ready", 20s)) << peer.Output();
  const auto created = Minus(ShmFiles(), before);
  if (expect_shm) {
    ASSERT_FALSE(created.empty()) << "a '" << transport << "' participant made no /dev/shm file";
  } else {
    EXPECT_TRUE(created.empty()) << "the '" << transport << "' profile uses shared memory";
  }
  peer.Signal(signal_number);
  EXPECT_EQ(peer.WaitExit(15s), 0) << peer.Output();
  const auto after = ShmFiles();
  for (const auto& file : created) EXPECT_FALSE(after.count(file)) << "left behind: " << file;
}

TEST(CleanShutdown, SigtermRemovesSharedMemoryFiles) { ExpectCleanStop("local", SIGTERM, true); }
TEST(CleanShutdown, SigintRemovesSharedMemoryFiles) { ExpectCleanStop("local", SIGINT, true); }
TEST(CleanShutdown, LoopbackProfileUsesNoSharedMemory) {
  ExpectCleanStop("loopback", SIGTERM, false);
}

}  // namespace
