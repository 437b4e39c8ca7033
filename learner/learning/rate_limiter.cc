#include "learner/learning/rate_limiter.h"

#include <stdexcept>

namespace gw::learner {

RateLimiter::RateLimiter(double samples_per_insert, int64_t min_size_to_sample, double error_buffer)
    : samples_per_insert_(samples_per_insert),
      min_size_to_sample_(min_size_to_sample),
      min_diff_(min_size_to_sample * samples_per_insert - error_buffer),
      max_diff_(min_size_to_sample * samples_per_insert + error_buffer) {
  if (!(samples_per_insert > 0) || min_size_to_sample < 1 || !(error_buffer > 0)) {
    throw std::invalid_argument(
        "RateLimiter needs samples_per_insert > 0, min_size_to_sample >= 1, error_buffer > 0");
  }
}

bool RateLimiter::InsertAllowedLocked() const {
  if (counts_.inserted < min_size_to_sample_) return true;
  return counts_.inserted * samples_per_insert_ - counts_.sampled <= max_diff_;
}

bool RateLimiter::SampleAllowedLocked(int64_t n) const {
  if (counts_.inserted < min_size_to_sample_) return false;
  return counts_.inserted * samples_per_insert_ - counts_.sampled - n >= min_diff_;
}

bool RateLimiter::AwaitInsert(int64_t n, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return cancelled_ || InsertAllowedLocked(); }) ||
      cancelled_) {
    return false;
  }
  counts_.inserted += n;
  lock.unlock();
  changed_.notify_all();
  return true;
}

bool RateLimiter::AwaitSample(int64_t n, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return cancelled_ || SampleAllowedLocked(n); }) ||
      cancelled_) {
    return false;
  }
  counts_.sampled += n;
  lock.unlock();
  changed_.notify_all();
  return true;
}

bool RateLimiter::CanInsert() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return InsertAllowedLocked();
}

bool RateLimiter::CanSample(int64_t n) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return SampleAllowedLocked(n);
}

void RateLimiter::Cancel() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancelled_ = true;
  }
  changed_.notify_all();
}

void RateLimiter::Reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  cancelled_ = false;
}

RateLimiterCounts RateLimiter::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

void RateLimiter::set_counts(const RateLimiterCounts& counts) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    counts_ = counts;
  }
  changed_.notify_all();
}

}  // namespace gw::learner
