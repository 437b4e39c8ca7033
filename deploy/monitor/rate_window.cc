#include "deploy/monitor/rate_window.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gw::monitor {

RateWindow::RateWindow(size_t window_samples) : window_samples_(window_samples) {
  if (window_samples < 2) {
    throw std::invalid_argument("a rate window needs at least 2 samples, got " +
                                std::to_string(window_samples));
  }
}

void RateWindow::Add(double arrival_s, uint32_t bytes) {
  samples_.push_back({arrival_s, bytes});
  while (samples_.size() > window_samples_) samples_.pop_front();
}

std::optional<HzStats> RateWindow::Hz() const {
  if (samples_.size() < 2) return std::nullopt;
  const double span_s = samples_.back().arrival_s - samples_.front().arrival_s;
  if (!(span_s > 0)) return std::nullopt;
  HzStats stats;
  stats.window = samples_.size();
  const double periods = static_cast<double>(samples_.size() - 1);
  stats.mean_rate_hz = periods / span_s;
  const double mean_period_s = span_s / periods;
  stats.min_period_s = INFINITY;
  stats.max_period_s = 0;
  double squares = 0;
  for (size_t i = 1; i < samples_.size(); ++i) {
    const double period_s = samples_[i].arrival_s - samples_[i - 1].arrival_s;
    stats.min_period_s = std::min(stats.min_period_s, period_s);
    stats.max_period_s = std::max(stats.max_period_s, period_s);
    squares += (period_s - mean_period_s) * (period_s - mean_period_s);
  }
  stats.period_std_s = std::sqrt(squares / periods);
  stats.max_rate_hz = stats.min_period_s > 0 ? 1.0 / stats.min_period_s : INFINITY;
  stats.min_rate_hz = 1.0 / stats.max_period_s;
  return stats;
}

std::optional<BwStats> RateWindow::Bw() const {
  if (samples_.size() < 2) return std::nullopt;
  const double span_s = samples_.back().arrival_s - samples_.front().arrival_s;
  if (!(span_s > 0)) return std::nullopt;
  BwStats stats;
  stats.window = samples_.size();
  uint64_t total = 0, after_first = 0;
  stats.min_bytes = UINT32_MAX;
  for (size_t i = 0; i < samples_.size(); ++i) {
    total += samples_[i].bytes;
    if (i > 0) after_first += samples_[i].bytes;
    stats.min_bytes = std::min(stats.min_bytes, samples_[i].bytes);
    stats.max_bytes = std::max(stats.max_bytes, samples_[i].bytes);
  }
  // The first sample's bytes arrived before the span began: they are not part of its rate.
  stats.bytes_per_s = static_cast<double>(after_first) / span_s;
  stats.mean_bytes = static_cast<double>(total) / static_cast<double>(samples_.size());
  return stats;
}

}  // namespace gw::monitor
