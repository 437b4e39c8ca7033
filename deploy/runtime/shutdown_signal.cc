#include "deploy/runtime/shutdown_signal.h"

#include <semaphore.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>

namespace gw::deploy {
namespace {

// Only async-signal-safe operations in the handler: an atomic store and sem_post.
std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};
sem_t g_wake;
std::atomic<bool> g_installed{false};

void OnSignal(int signal_number) {
  if (g_requested.exchange(true)) _exit(128 + signal_number);  // second signal: stop now
  g_signal.store(signal_number);
  sem_post(&g_wake);
}

void EnsureSemaphore() {
  static const bool ready = [] { return sem_init(&g_wake, 0, 0) == 0; }();
  (void)ready;
}

}  // namespace

void ShutdownSignal::Install() {
  EnsureSemaphore();
  if (g_installed.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = &OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool ShutdownSignal::Requested() { return g_requested.load(); }

bool ShutdownSignal::WaitFor(std::chrono::milliseconds timeout) {
  EnsureSemaphore();
  if (Requested()) return true;
  timespec deadline{};
  clock_gettime(CLOCK_REALTIME, &deadline);
  const auto ns = deadline.tv_nsec + (timeout.count() % 1000) * 1000000L;
  deadline.tv_sec += timeout.count() / 1000 + ns / 1000000000L;
  deadline.tv_nsec = ns % 1000000000L;
  while (sem_timedwait(&g_wake, &deadline) != 0) {
    if (errno != EINTR) return Requested();
  }
  sem_post(&g_wake);  // keep the request visible to every other waiter
  return true;
}

int ShutdownSignal::Signal() { return g_signal.load(); }

void ShutdownSignal::Request() {
  EnsureSemaphore();
  if (g_requested.exchange(true)) return;
  sem_post(&g_wake);
}

}  // namespace gw::deploy
