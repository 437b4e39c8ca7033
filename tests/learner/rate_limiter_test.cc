// RateLimiter: a fast inserter and a slow sampler on two threads; the sampled/inserted ratio
// stays within the error buffer of samples_per_insert at every point both sides observe, the
// inserter is throttled (it cannot run ahead), and samples wait for min_size_to_sample.
#include "learner/learning/rate_limiter.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace gw::learner {
namespace {

using std::chrono::milliseconds;

TEST(RateLimiter, SamplesWaitForTheMinimumSize) {
  RateLimiter limiter(4.0, 100, 50);
  EXPECT_FALSE(limiter.CanSample(1));
  EXPECT_FALSE(limiter.AwaitSample(1, milliseconds(10)));
  ASSERT_TRUE(limiter.AwaitInsert(99, milliseconds(10)));
  EXPECT_FALSE(limiter.CanSample(1));
  ASSERT_TRUE(limiter.AwaitInsert(1, milliseconds(10)));
  EXPECT_TRUE(limiter.CanSample(1));
  // diff = 100 * 4 = 400; min_diff = 400 - 50: at most 50 samples until the next insert.
  EXPECT_TRUE(limiter.AwaitSample(50, milliseconds(10)));
  EXPECT_FALSE(limiter.AwaitSample(1, milliseconds(10)));
}

TEST(RateLimiter, InsertsWaitWhenSamplingFallsBehind) {
  RateLimiter limiter(4.0, 10, 20);
  // Up to the minimum size inserts are free; beyond it only while diff <= 40 + 20.
  ASSERT_TRUE(limiter.AwaitInsert(10, milliseconds(10)));  // diff 40
  ASSERT_TRUE(limiter.AwaitInsert(5, milliseconds(10)));   // diff 60
  EXPECT_TRUE(limiter.AwaitInsert(1, milliseconds(10)));   // admitted at 60, now 64
  EXPECT_FALSE(limiter.AwaitInsert(1, milliseconds(10)));  // 64 > 60: blocked
  ASSERT_TRUE(limiter.AwaitSample(10, milliseconds(10)));  // diff 54
  EXPECT_TRUE(limiter.AwaitInsert(1, milliseconds(10)));
}

TEST(RateLimiter, HoldsItsRatioUnderAFastInserterAndASlowSampler) {
  const double spi = 8.0, error_buffer = 256;
  const int64_t min_size = 64;
  RateLimiter limiter(spi, min_size, error_buffer);
  std::atomic<bool> stop{false};
  std::atomic<int64_t> worst_excess{0};
  const auto check = [&] {
    const RateLimiterCounts c = limiter.counts();
    if (c.inserted < min_size) return;
    // |inserted * spi - sampled - min_size * spi| stays within the buffer plus one unit
    // (an admitted insert of 16 transitions, a sample of 32).
    const double diff = c.inserted * spi - c.sampled - min_size * spi;
    const int64_t excess = static_cast<int64_t>(std::abs(diff) - error_buffer - 16 * spi);
    int64_t prev = worst_excess.load();
    while (excess > prev && !worst_excess.compare_exchange_weak(prev, excess)) {
    }
  };
  std::thread inserter([&] {
    while (!stop) {
      if (limiter.AwaitInsert(16, milliseconds(50))) check();
    }
  });
  std::thread sampler([&] {
    for (int i = 0; i < 400; ++i) {
      if (limiter.AwaitSample(32, milliseconds(500))) check();
      std::this_thread::sleep_for(std::chrono::microseconds(200));  // the slow side
    }
  });
  sampler.join();
  stop = true;
  limiter.Cancel();
  inserter.join();
  const RateLimiterCounts c = limiter.counts();
  EXPECT_EQ(c.sampled, 400 * 32);
  EXPECT_LE(worst_excess.load(), 0);
  // The inserter was throttled to the sampler's pace, not free-running.
  EXPECT_NEAR(static_cast<double>(c.sampled) / (c.inserted - min_size), spi, 1.0);
}

// Both waits would time out after 60 s; Cancel() must end them at once. The 5 s bound is far
// above any wake-up latency and far below the timeout, so it tells the two apart on any machine.
TEST(RateLimiter, CancelReleasesWaiters) {
  RateLimiter limiter(1.0, 1000, 10);
  ASSERT_TRUE(limiter.AwaitInsert(1011, milliseconds(10)));  // past max_diff: inserts wait
  ASSERT_FALSE(limiter.CanInsert());
  ASSERT_FALSE(limiter.CanSample(100000));
  std::atomic<int> waiting{0};
  std::atomic<bool> sample_result{true}, insert_result{true};
  std::thread sampler([&] {
    ++waiting;
    sample_result = limiter.AwaitSample(100000, milliseconds(60000));
  });
  std::thread inserter([&] {
    ++waiting;
    insert_result = limiter.AwaitInsert(100000, milliseconds(60000));
  });
  while (waiting < 2) std::this_thread::yield();
  std::this_thread::sleep_for(milliseconds(50));  // let both reach their wait
  const auto cancelled_at = std::chrono::steady_clock::now();
  limiter.Cancel();
  sampler.join();
  inserter.join();
  EXPECT_LT(std::chrono::steady_clock::now() - cancelled_at, std::chrono::seconds(5));
  EXPECT_FALSE(sample_result);
  EXPECT_FALSE(insert_result);
}

}  // namespace
}  // namespace gw::learner
