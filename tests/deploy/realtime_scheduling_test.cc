// RequestRealtimeScheduling: the policy it grants is the calling thread's and is inherited by
// the threads that thread creates (how Fast DDS's threads get it); what it cannot get is
// reported, never thrown; a priority outside SCHED_FIFO's range is a caller's error.
#include "deploy/runtime/realtime_scheduling.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mman.h>

#include <stdexcept>
#include <thread>

namespace gw::deploy {
namespace {

TEST(RealtimeScheduling, ZeroAsksForNothing) {
  const RealtimeResult r = RequestRealtimeScheduling(0);
  EXPECT_FALSE(r.scheduled);
  EXPECT_FALSE(r.memory_locked);
  EXPECT_TRUE(r.refused.empty());
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
}

TEST(RealtimeScheduling, APriorityOutsideTheRangeIsRefused) {
  EXPECT_THROW(RequestRealtimeScheduling(100), std::invalid_argument);
  EXPECT_THROW(RequestRealtimeScheduling(-1), std::invalid_argument);
}

TEST(RealtimeScheduling, GrantedOrReportedAndInheritedByNewThreads) {
  // On a thread of its own, so that the test process's main thread keeps its policy.
  RealtimeResult result;
  int policy = -1, priority = -1, child_policy = -1;
  std::thread([&] {
    result = RequestRealtimeScheduling(7);
    sched_param p{};
    policy = sched_getscheduler(0);
    sched_getparam(0, &p);
    priority = p.sched_priority;
    std::thread([&] { child_policy = sched_getscheduler(0); }).join();
  }).join();
  if (result.memory_locked) munlockall();
  if (result.scheduled) {
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(priority, 7);
    EXPECT_EQ(child_policy, SCHED_FIFO);
  } else {
    // Without the privilege: a reason, and the normal scheduler.
    EXPECT_NE(result.refused.find("SCHED_FIFO 7"), std::string::npos) << result.refused;
    EXPECT_EQ(policy, SCHED_OTHER);
  }
  if (!result.memory_locked) {
    EXPECT_FALSE(result.refused.empty());
  }
}

}  // namespace
}  // namespace gw::deploy
