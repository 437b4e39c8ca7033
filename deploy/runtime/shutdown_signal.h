// SIGINT / SIGTERM turned into an orderly stop.
//
// Install() replaces the default actions (which end a process without running destructors,
// leaving Fast DDS shared-memory files behind in /dev/shm) with a handler that only records the
// request. Main loops poll Requested() or block in WaitFor(); after the loop returns, normal
// destruction closes every DDS participant cleanly. A second signal while stopping ends the
// process at once (exit code 128 + signal), for an operator who does not want to wait.
#pragma once

#include <chrono>

namespace gw::deploy {

class ShutdownSignal {
 public:
  static void Install();
  static bool Requested();
  // Blocks until a stop was requested or the timeout passed; true if requested.
  static bool WaitFor(std::chrono::milliseconds timeout);
  // The signal that asked to stop (SIGINT, SIGTERM), 0 if none yet.
  static int Signal();
  // For tests and for a process that decides to stop itself.
  static void Request();
};

}  // namespace gw::deploy
