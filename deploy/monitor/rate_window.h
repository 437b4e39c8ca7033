// Rate and bandwidth of a topic over a sliding window of its last N samples, as `gw-monitor hz`
// and `bw` print them (ros2 topic hz / bw measure the same way: arrival times at the reader).
//
// Hz: the mean rate is (N - 1) / (newest arrival - oldest arrival); min, max and std dev are of
// the N - 1 periods between arrivals, in seconds, and the rates they stand for (the shortest
// period is the highest rate). Bw: bytes/s is the window's bytes after its first sample over
// its time span; message sizes mean / min / max over the whole window.
// Not thread-safe: one thread adds and reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace gw::monitor {

struct HzStats {
  double mean_rate_hz = 0;
  double min_rate_hz = 0, max_rate_hz = 0;  // 1 / longest period, 1 / shortest period
  double min_period_s = 0, max_period_s = 0;
  double period_std_s = 0;
  size_t window = 0;  // samples in the window
};

struct BwStats {
  double bytes_per_s = 0;
  double mean_bytes = 0;
  uint32_t min_bytes = 0, max_bytes = 0;
  size_t window = 0;
};

class RateWindow {
 public:
  // window_samples >= 2.
  explicit RateWindow(size_t window_samples);

  // A sample that arrived at `arrival_s` (a monotone clock) weighing `bytes`.
  void Add(double arrival_s, uint32_t bytes);
  size_t size() const { return samples_.size(); }
  // nullopt until two samples with distinct arrival times are in the window.
  std::optional<HzStats> Hz() const;
  std::optional<BwStats> Bw() const;

 private:
  struct Sample {
    double arrival_s;
    uint32_t bytes;
  };
  size_t window_samples_;
  std::deque<Sample> samples_;
};

}  // namespace gw::monitor
