// Real-time scheduling for a process whose loop bounds a safety figure (the manipulator agent).
//
// SCHED_FIFO at `priority` for the calling thread, and memory locked (no page fault in the loop).
// Call it on the main thread before any other thread exists: threads inherit the policy from the
// thread that creates them, and that is how Fast DDS's receive threads, which a process cannot
// configure in Fast DDS 2.9, get it too. Without the privilege (CAP_SYS_NICE, an RLIMIT_RTPRIO,
// RLIMIT_MEMLOCK) the process goes on under the normal scheduler; what was refused is returned so
// that the caller logs it. The kernel's RT throttling (sched_rt_runtime_us) still leaves the rest
// of the machine 5 % of each second, so a runaway loop cannot freeze it.
#pragma once

#include <string>

namespace gw::deploy {

struct RealtimeResult {
  bool scheduled = false;  // SCHED_FIFO was granted
  bool memory_locked = false;
  std::string refused;  // what was refused and why, empty when both were granted
};

// priority 1..99 (SCHED_FIFO); 0 asks for nothing and returns an empty result.
RealtimeResult RequestRealtimeScheduling(int priority);

}  // namespace gw::deploy
