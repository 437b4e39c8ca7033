// RateWindow against closed forms: fixed and alternating periods, bandwidth of fixed sizes, and
// a window that slides.
#include "deploy/monitor/rate_window.h"

#include <gtest/gtest.h>

#include <stdexcept>

using gw::monitor::RateWindow;

TEST(RateWindow, AFixedPeriodIsItsRateWithNoSpread) {
  RateWindow window(100);
  for (int i = 0; i <= 20; ++i) window.Add(5.0 + 0.1 * i, 100);
  const auto hz = window.Hz();
  ASSERT_TRUE(hz);
  EXPECT_NEAR(hz->mean_rate_hz, 10.0, 1e-9);
  EXPECT_NEAR(hz->min_period_s, 0.1, 1e-9);
  EXPECT_NEAR(hz->max_period_s, 0.1, 1e-9);
  EXPECT_NEAR(hz->period_std_s, 0.0, 1e-9);
  EXPECT_EQ(hz->window, 21u);
}

TEST(RateWindow, AlternatingPeriodsGiveTheirMeanRateExtremesAndStdDev) {
  // Periods 0.1 and 0.3 s in turn: mean period 0.2 s (5 Hz), std dev 0.1 s.
  RateWindow window(100);
  double t = 0;
  window.Add(t, 10);
  for (int i = 0; i < 10; ++i) {
    t += i % 2 == 0 ? 0.1 : 0.3;
    window.Add(t, 10);
  }
  const auto hz = window.Hz();
  ASSERT_TRUE(hz);
  EXPECT_NEAR(hz->mean_rate_hz, 5.0, 1e-9);
  EXPECT_NEAR(hz->min_period_s, 0.1, 1e-9);
  EXPECT_NEAR(hz->max_period_s, 0.3, 1e-9);
  EXPECT_NEAR(hz->max_rate_hz, 10.0, 1e-9);
  EXPECT_NEAR(hz->min_rate_hz, 1.0 / 0.3, 1e-9);
  EXPECT_NEAR(hz->period_std_s, 0.1, 1e-9);
}

TEST(RateWindow, BandwidthIsTheBytesAfterTheFirstSampleOverTheSpan) {
  // 10 Hz of 1000 B, then 10 Hz of 3000 B: over 2 s, 10 * 1000 + 10 * 3000 B after the first.
  RateWindow window(1000);
  for (int i = 0; i <= 20; ++i) window.Add(0.1 * i, i <= 10 ? 1000 : 3000);
  const auto bw = window.Bw();
  ASSERT_TRUE(bw);
  EXPECT_NEAR(bw->bytes_per_s, (9 * 1000 + 1000 + 10 * 3000) / 2.0, 1e-6);
  EXPECT_EQ(bw->min_bytes, 1000u);
  EXPECT_EQ(bw->max_bytes, 3000u);
  EXPECT_NEAR(bw->mean_bytes, (11 * 1000.0 + 10 * 3000.0) / 21.0, 1e-9);
}

TEST(RateWindow, TheWindowKeepsOnlyTheLastSamples) {
  RateWindow window(3);
  // Slow at first (1 Hz), then fast (20 Hz): a window of 3 sees only the fast part.
  for (double t : {0.0, 1.0, 2.0, 2.05, 2.10}) window.Add(t, 1);
  EXPECT_EQ(window.size(), 3u);
  EXPECT_NEAR(window.Hz()->mean_rate_hz, 20.0, 1e-9);
}

TEST(RateWindow, NoRateBeforeTwoSamplesApartInTime) {
  RateWindow window(10);
  EXPECT_FALSE(window.Hz());
  window.Add(1.0, 1);
  EXPECT_FALSE(window.Hz());
  window.Add(1.0, 1);
  EXPECT_FALSE(window.Hz());
  EXPECT_FALSE(window.Bw());
  EXPECT_THROW(RateWindow(1), std::invalid_argument);
}
