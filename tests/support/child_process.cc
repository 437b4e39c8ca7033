#include "tests/support/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

extern char** environ;

namespace gw::testing {

namespace {

// Every process a ChildProcess starts, and everything it starts in turn, inherits this variable
// with a value unique to that ChildProcess: what a script started in the background (and
// setsid, a double fork or a new process group cannot hide) is found by it, in
// /proc/PID/environ, and killed with the script.
constexpr std::string_view kTagVariable = "GWNAV_TEST_CHILD";

std::string NewTag() {
  static std::atomic<int> serial{0};
  return std::to_string(::getpid()) + "." + std::to_string(serial++);
}

// /proc/PID/stat's fields after the command's closing parenthesis: state first, flags seventh.
std::vector<std::string> StatFieldsAfterCommand(const std::string& proc_dir) {
  const std::string stat = ReadFile(proc_dir + "/stat");
  const size_t close = stat.rfind(')');
  std::vector<std::string> fields;
  if (close == std::string::npos) return fields;
  std::istringstream rest(stat.substr(close + 1));
  for (std::string field; rest >> field;) fields.push_back(field);
  return fields;
}

// Whether the process can ever have an environment: not a kernel thread (PF_KTHREAD) and not
// a zombie (the kernel freed its memory).
bool CanHaveEnvironment(const std::string& proc_dir) {
  constexpr unsigned long kKernelThreadFlag = 0x00200000;  // PF_KTHREAD, include/linux/sched.h
  const std::vector<std::string> fields = StatFieldsAfterCommand(proc_dir);
  if (fields.size() < 7 || fields[0] == "Z" || fields[0] == "X") return false;
  return (std::stoul(fields[6]) & kKernelThreadFlag) == 0;
}

// A process's environment (NUL-terminated entries); nullopt if it cannot be read (another
// user's process, or one that ended). A process in the middle of execve reads as empty: the
// kernel has installed its new memory but not yet recorded where the copied environment lies.
// A script's background child is often there when it is killed (bash forks, the child execs
// setsid, setsid execs sleep), and a scan that took that empty read for "untagged" left the
// child running (child_process_test, under .ci/run's load); so an empty read of a process that
// can have an environment is repeated until the exec is through (bounded: 200 ms).
std::optional<std::string> ReadEnvironment(const std::string& proc_dir) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::ifstream file(proc_dir + "/environ", std::ios::binary);
    if (!file) return std::nullopt;
    std::ostringstream text;
    text << file.rdbuf();
    if (!text.str().empty() || !CanHaveEnvironment(proc_dir)) return text.str();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return std::string();
}

// Pids of the processes whose environment holds kTagVariable=tag.
std::vector<pid_t> TaggedProcesses(const std::string& tag) {
  const std::string entry = std::string(kTagVariable) + "=" + tag;
  std::vector<pid_t> pids;
  std::error_code error;
  for (const auto& dir : std::filesystem::directory_iterator("/proc", error)) {
    const std::string name = dir.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::optional<std::string> read = ReadEnvironment(dir.path().string());
    if (!read) continue;
    const std::string& environment = *read;
    // Entries are NUL-terminated: match a whole one.
    for (size_t at = 0; at < environment.size();) {
      const size_t end = environment.find('\0', at);
      const size_t length = (end == std::string::npos ? environment.size() : end) - at;
      if (std::string_view(environment).substr(at, length) == entry) {
        pids.push_back(static_cast<pid_t>(std::stol(name)));
        break;
      }
      if (end == std::string::npos) break;
      at = end + 1;
    }
  }
  return pids;
}

// SIGKILLs every process with the tag until none is left (bounded: a process forked between
// two scans is found by the next one), and reaps those that are this process's children.
void KillTagged(const std::string& tag) {
  std::vector<pid_t> killed;
  for (int round = 0; round < 200; ++round) {
    const std::vector<pid_t> pids = TaggedProcesses(tag);
    if (pids.empty()) break;
    for (const pid_t pid : pids) {
      ::kill(pid, SIGKILL);
      killed.push_back(pid);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (const pid_t pid : pids) ::waitpid(pid, nullptr, WNOHANG);  // only ours; others: ECHILD
  }
  // A killed process loses its environment (the kernel frees its memory) before it has ended,
  // so the scan above can stop naming it while it still exits: on a loaded machine it then
  // outlived the ChildProcess (child_process_test, once in CI). Wait until each is gone.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (const pid_t pid : killed) {
    while (ProcessRunning(pid) && std::chrono::steady_clock::now() < deadline) {
      ::waitpid(pid, nullptr, WNOHANG);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::waitpid(pid, nullptr, WNOHANG);
  }
}

// The test process adopts what its children leave behind (PR_SET_CHILD_SUBREAPER), so an
// orphan of a killed script becomes its child, and KillTagged reaps it instead of leaving a
// zombie to a container's init that may never wait for it.
void BecomeSubreaper() {
  static const bool done = [] {
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
    return true;
  }();
  (void)done;
}

}  // namespace

bool ProcessRunning(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  const std::vector<std::string> fields = StatFieldsAfterCommand("/proc/" + std::to_string(pid));
  return !fields.empty() && fields[0] != "Z";
}

ChildProcess::ChildProcess(std::vector<std::string> argv, std::string output_path)
    : tag_(NewTag()), output_path_(std::move(output_path)) {
  BecomeSubreaper();
  std::vector<char*> args;
  for (auto& arg : argv) args.push_back(arg.data());
  args.push_back(nullptr);
  // The child's environment is built here, not after fork: between fork and exec a child of a
  // threaded process may call only async-signal-safe functions, which setenv is not.
  std::vector<std::string> environment;
  for (char** entry = environ; *entry; ++entry) {
    if (std::string_view(*entry).substr(0, kTagVariable.size() + 1) !=
        std::string(kTagVariable) + "=") {
      environment.emplace_back(*entry);
    }
  }
  environment.push_back(std::string(kTagVariable) + "=" + tag_);
  std::vector<char*> envp;
  for (auto& entry : environment) envp.push_back(entry.data());
  envp.push_back(nullptr);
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
    ::execve(args[0], args.data(), envp.data());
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
  // Whatever it started and left running (a script's background processes) goes with it.
  if (pid_ > 0) KillTagged(tag_);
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
