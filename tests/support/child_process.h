// A child process for multi-process tests and benchmarks: started with fork + exec, its stdin
// /dev/null, its stdout and stderr written to a file, always ended (SIGKILL by recorded pid, then
// reaped) when the object goes away, together with every process it started that still runs
// (a script's background processes, found by an environment tag they inherit), and killed by
// the kernel (PR_SET_PDEATHSIG) if the test process dies without getting that far, so no test
// leaves a process behind. (A script's children that outlive a test process killed outright
// are not covered: only its direct child gets the death signal.)
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gw::testing {

class ChildProcess {
 public:
  // argv[0] is the executable path. Output goes to output_path (truncated).
  ChildProcess(std::vector<std::string> argv, std::string output_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void Signal(int signal_number) const;
  // Exit code (or 128 + signal) once it ended; nullopt if still running after timeout.
  std::optional<int> WaitExit(std::chrono::milliseconds timeout);
  // Polls the output file until it contains `needle`; false on timeout or early exit.
  bool WaitForOutput(std::string_view needle, std::chrono::milliseconds timeout);
  std::string Output() const;

 private:
  std::string tag_;  // value of GWNAV_TEST_CHILD in its environment and its descendants'
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string output_path_;
};

// Whether `pid` still runs: it exists and is not a zombie.
bool ProcessRunning(pid_t pid);

// Folder of the running executable (build/bin).
std::string ExecutableDir();
// A gwnav executable beside it (build/bin/NAME).
inline std::string Executable(const std::string& name) { return ExecutableDir() + "/" + name; }

// The DDS domain CTest gave this test (GWNAV_TEST_DOMAIN), unique per test executable.
int TestDomain();

// The repository's root (GWNAV_SOURCE_DIR, which CTest sets for every test): scripts such as
// deploy/pki.sh and deploy/testbench.sh, default configs.
std::string SourceDir();

// A file's whole content, bytes as they are; "" if it cannot be read.
std::string ReadFile(const std::string& path);

// A fresh, empty temporary folder for this test's files, under the system temp folder
// ($TMPDIR). It and everything in it are removed when the test process exits normally, however
// the test ended (an ASSERT that returned early included); deploy/test.sh fails the run if a
// test left anything behind, which catches what a crash leaves.
std::string MakeTempDir(std::string_view prefix);

}  // namespace gw::testing
