// RateLimiter: holds the ratio of sampled to inserted transitions near samples_per_insert, in
// the manner of DeepMind Reverb's SampleToInsertRatio: with
//   diff = inserted * samples_per_insert - sampled,
// a sample of n transitions waits until inserted >= min_size_to_sample and
// diff - n >= min_size_to_sample * samples_per_insert - error_buffer, and an insert waits
// while diff > min_size_to_sample * samples_per_insert + error_buffer (an insert of a whole
// episode is admitted as one unit). So a fast inserter is throttled by a slow sampler and vice
// versa, and the update-to-data ratio is a config value, not an accident of CPU speed.
// Thread safety: all members may be called from any thread. Cancel() releases every waiter.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace gw::learner {

struct RateLimiterCounts {
  int64_t inserted = 0;
  int64_t sampled = 0;
};

class RateLimiter {
 public:
  RateLimiter(double samples_per_insert, int64_t min_size_to_sample, double error_buffer);

  // Wait until n transitions may be inserted / sampled, then count them. False on timeout or
  // after Cancel() (nothing counted).
  bool AwaitInsert(int64_t n, std::chrono::milliseconds timeout);
  bool AwaitSample(int64_t n, std::chrono::milliseconds timeout);
  // Whether one would pass now (no wait, nothing counted).
  bool CanInsert() const;
  bool CanSample(int64_t n) const;

  void Cancel();
  void Reset();  // clears the cancellation (a paused trainer resumes)

  RateLimiterCounts counts() const;
  void set_counts(const RateLimiterCounts& counts);  // checkpoint restore
  double samples_per_insert() const { return samples_per_insert_; }

 private:
  bool InsertAllowedLocked() const;
  bool SampleAllowedLocked(int64_t n) const;

  const double samples_per_insert_;
  const int64_t min_size_to_sample_;
  const double min_diff_, max_diff_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  RateLimiterCounts counts_;
  bool cancelled_ = false;
};

}  // namespace gw::learner
