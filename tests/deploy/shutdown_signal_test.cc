#include "deploy/runtime/shutdown_signal.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>

namespace {

using namespace std::chrono_literals;
using gw::deploy::ShutdownSignal;

TEST(ShutdownSignal, SigtermIsRecordedNotFatalAndWakesWaiters) {
  ShutdownSignal::Install();
  EXPECT_FALSE(ShutdownSignal::Requested());
  EXPECT_FALSE(ShutdownSignal::WaitFor(20ms));  // times out while nothing was asked
  ::raise(SIGTERM);                            // the default action would end this test
  EXPECT_TRUE(ShutdownSignal::WaitFor(5s));
  EXPECT_TRUE(ShutdownSignal::Requested());
  EXPECT_EQ(ShutdownSignal::Signal(), SIGTERM);
  EXPECT_TRUE(ShutdownSignal::WaitFor(0ms));  // stays requested for every later waiter
}

}  // namespace
