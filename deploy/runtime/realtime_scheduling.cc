#include "deploy/runtime/realtime_scheduling.h"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace gw::deploy {

RealtimeResult RequestRealtimeScheduling(int priority) {
  RealtimeResult result;
  if (priority == 0) return result;
  if (priority < sched_get_priority_min(SCHED_FIFO) ||
      priority > sched_get_priority_max(SCHED_FIFO))
    throw std::invalid_argument("real-time priority " + std::to_string(priority) +
                                " outside SCHED_FIFO's 1..99");
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
    result.scheduled = true;
  } else {
    result.refused = "SCHED_FIFO " + std::to_string(priority) + ": " + std::strerror(errno);
  }
  // MCL_FUTURE under a finite RLIMIT_MEMLOCK would make a later allocation (a thread's stack, a
  // DDS buffer) fail once the limit is reached, so memory is locked only when nothing limits it.
  rlimit memlock{};
  const bool unlimited =
      getrlimit(RLIMIT_MEMLOCK, &memlock) == 0 && memlock.rlim_cur == RLIM_INFINITY;
  if (unlimited && mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    result.memory_locked = true;
  } else if (!unlimited) {
    if (!result.refused.empty()) result.refused += "; ";
    result.refused += "memory not locked: RLIMIT_MEMLOCK is finite";
  } else {
    if (!result.refused.empty()) result.refused += "; ";
    result.refused += std::string("mlockall: ") + std::strerror(errno);
  }
  return result;
}

}  // namespace gw::deploy
