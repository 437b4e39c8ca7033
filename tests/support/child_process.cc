#include "tests/support/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace gw::testing {

ChildProcess::ChildProcess(std::vector<std::string> argv, std::string output_path)
    : output_path_(std::move(output_path)) {
  std::vector<char*> args;
  for (auto& arg : argv) args.push_back(arg.data());
  args.push_back(nullptr);
  const int fd = ::open(output_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create " + output_path_);
  const pid_t test_pid = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // A test process that dies without running destructors (a sanitizer's abort, a crash)
    // takes its children with it instead of leaving them on its DDS domain. (The signal comes
    // when the forking thread ends: tests start children from their main thread.)
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != test_pid) _exit(127);  // it died before prctl took effect
    // No child reads the test's terminal: stdin is /dev/null.
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(args[0], args.data());
    _exit(127);
  }
  ::close(fd);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exit_code_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

void ChildProcess::Signal(int signal_number) const {
  if (pid_ > 0 && !exit_code_) ::kill(pid_, signal_number);
}

std::optional<int> ChildProcess::WaitExit(std::chrono::milliseconds timeout) {
  if (exit_code_) return exit_code_;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool ChildProcess::WaitForOutput(std::string_view needle, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (Output().find(needle) != std::string::npos) return true;
    if (WaitExit(std::chrono::milliseconds(0))) return Output().find(needle) != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::string ChildProcess::Output() const { return ReadFile(output_path_); }

std::string ExecutableDir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
}

int TestDomain() {
  const char* domain = std::getenv("GWNAV_TEST_DOMAIN");
  if (!domain) throw std::runtime_error("GWNAV_TEST_DOMAIN is not set: run the tests via ctest");
  return std::atoi(domain);
}

std::string SourceDir() {
  const char* dir = std::getenv("GWNAV_SOURCE_DIR");
  if (!dir) throw std::runtime_error("GWNAV_SOURCE_DIR is not set: run the tests via ctest");
  return dir;
}

std::string ReadFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

namespace {

struct TempDirs {
  std::mutex mutex;
  std::vector<std::string> paths;
  bool removal_registered = false;
  pid_t owner = ::getpid();  // a forked child that exits must not remove its parent's folders
};

TempDirs& Registry() {
  static TempDirs* dirs = new TempDirs;  // never destroyed: the exit handler still needs it
  return *dirs;
}

void RemoveTempDirs() {
  TempDirs& dirs = Registry();
  if (::getpid() != dirs.owner) return;
  std::lock_guard<std::mutex> lock(dirs.mutex);
  for (const std::string& path : dirs.paths) {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  dirs.paths.clear();
}

}  // namespace

std::string MakeTempDir(std::string_view prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / prefix).string() + "XXXXXX";
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
  TempDirs& dirs = Registry();
  std::lock_guard<std::mutex> lock(dirs.mutex);
  if (!dirs.removal_registered) {
    if (std::atexit(RemoveTempDirs) != 0) {
      throw std::runtime_error("cannot register the removal of " + pattern);
    }
    dirs.removal_registered = true;
  }
  dirs.paths.push_back(pattern);
  return pattern;
}

}  // namespace gw::testing
