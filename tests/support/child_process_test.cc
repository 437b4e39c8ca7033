// ChildProcess ends what it started: its process, and what that process left running in the
// background, however it hid from its parent (a new session, a double fork).
#include "tests/support/child_process.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

namespace t = gw::testing;
using namespace std::chrono_literals;

namespace {

// Starts `script` under bash, which writes the background process's pid to PIDFILE, and
// returns that pid once written.
pid_t StartAndReadPid(t::ChildProcess& child, const std::string& pid_file) {
  for (int i = 0; i < 500; ++i) {
    const std::string text = t::ReadFile(pid_file);
    if (!text.empty() && text.back() == '\n') return static_cast<pid_t>(std::stol(text));
    std::this_thread::sleep_for(10ms);
  }
  ADD_FAILURE() << "no pid in " << pid_file << ": " << child.Output();
  return -1;
}

}  // namespace

TEST(ChildProcess, EndsTheBackgroundProcessesOfAScriptThatIsStillRunning) {
  const std::string dir = t::MakeTempDir("child_running");
  pid_t background = -1;
  {
    t::ChildProcess script(
        {"/bin/bash", "-c", "setsid sleep 600 & echo $! > " + dir + "/pid; wait"},
        dir + "/out.log");
    background = StartAndReadPid(script, dir + "/pid");
    ASSERT_GT(background, 0);
    EXPECT_TRUE(t::ProcessRunning(background));
  }
  EXPECT_FALSE(t::ProcessRunning(background))
      << "pid " << background << " outlived its ChildProcess";
}

TEST(ChildProcess, EndsWhatAScriptThatExitedLeftBehind) {
  const std::string dir = t::MakeTempDir("child_exited");
  pid_t background = -1;
  {
    // A double fork: the sleep's parent exits at once, the script too.
    t::ChildProcess script(
        {"/bin/bash", "-c", "( sleep 600 & echo $! > " + dir + "/pid ) ; exit 0"},
        dir + "/out.log");
    background = StartAndReadPid(script, dir + "/pid");
    ASSERT_EQ(script.WaitExit(10s), std::optional<int>(0)) << script.Output();
    ASSERT_GT(background, 0);
    EXPECT_TRUE(t::ProcessRunning(background));
  }
  EXPECT_FALSE(t::ProcessRunning(background))
      << "pid " << background << " outlived its ChildProcess";
}

TEST(ChildProcess, LeavesAnotherChildProcessAlone) {
  const std::string dir = t::MakeTempDir("child_other");
  t::ChildProcess kept({"/bin/sleep", "600"}, dir + "/kept.log");
  { t::ChildProcess ended({"/bin/sleep", "600"}, dir + "/ended.log"); }
  EXPECT_TRUE(t::ProcessRunning(kept.pid()));
  EXPECT_FALSE(kept.WaitExit(0ms).has_value());
}
