// Small measures over samples and time that processes and benchmarks report.
//
// Quantile(values, q): the sample at index min(n - 1, floor(q * n)) of the sorted values (q in
// [0, 1]: 0.5 the median, 0.99 the p99, 1 the maximum), 0 for no values. It takes the values
// by copy and only partially sorts them.
// EpochSeconds(): the wall clock, seconds since the epoch: the stamps on the wire
// (FluoroFrame.stamp_s, ManipulatorState.stamp_s) that another process on the host compares.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace gw::deploy {

inline double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const size_t k =
      std::min(values.size() - 1, static_cast<size_t>(q * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

inline double EpochSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace gw::deploy
