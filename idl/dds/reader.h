// A typed DDS data reader for one wire type (made by Participant::MakeReader<T>()).
//
// Reading is by polling or waiting (TakeNext / WaitForData), never by callbacks into user code,
// so no user lock is ever held inside a Fast DDS listener. Samples that carry no data (an
// instance disposed or unregistered) are skipped by TakeNext; liveliness changes are counted.
// Thread-safety: one thread reads at a time; the counters may be read from any thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace gw::dds {

struct LivelinessCounts {
  int alive_writers = 0;
  int not_alive_writers = 0;
  uint64_t lost_events = 0;  // times a writer went from alive to not alive
};

class UntypedReader {
 public:
  struct Impl;
  explicit UntypedReader(std::shared_ptr<Impl> impl);
  UntypedReader(UntypedReader&&) noexcept;
  UntypedReader& operator=(UntypedReader&&) noexcept;
  ~UntypedReader();

  // Takes the next sample with data into `sample`; false when none is waiting.
  // source_timestamp_ns (optional) receives the writer's clock at write time.
  bool TakeNext(void* sample, int64_t* source_timestamp_ns);
  // Blocks until a sample is waiting; false on timeout.
  bool WaitForData(std::chrono::milliseconds timeout);
  int MatchedWriters() const;
  bool WaitForMatchedWriters(int count, std::chrono::milliseconds timeout) const;
  LivelinessCounts Liveliness() const;
  uint64_t SamplesLost() const;
  uint64_t DeadlinesMissed() const;

 private:
  std::shared_ptr<Impl> impl_;
};

template <class T>
class Reader {
 public:
  explicit Reader(UntypedReader reader) : reader_(std::move(reader)) {}

  std::optional<T> TakeNext(int64_t* source_timestamp_ns = nullptr) {
    T sample;
    if (!reader_.TakeNext(&sample, source_timestamp_ns)) return std::nullopt;
    return sample;
  }
  // Appends up to max_samples waiting samples to out; returns how many.
  size_t TakeAvailable(std::vector<T>& out, size_t max_samples = SIZE_MAX) {
    size_t taken = 0;
    T sample;
    while (taken < max_samples && reader_.TakeNext(&sample, nullptr)) {
      out.push_back(std::move(sample));
      ++taken;
    }
    return taken;
  }
  // Waits up to timeout for the next sample.
  std::optional<T> WaitTakeNext(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (auto sample = TakeNext()) return sample;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !reader_.WaitForData(left)) return TakeNext();
    }
  }
  bool WaitForData(std::chrono::milliseconds timeout) { return reader_.WaitForData(timeout); }
  int MatchedWriters() const { return reader_.MatchedWriters(); }
  bool WaitForMatchedWriters(int count, std::chrono::milliseconds timeout) const {
    return reader_.WaitForMatchedWriters(count, timeout);
  }
  LivelinessCounts Liveliness() const { return reader_.Liveliness(); }
  uint64_t SamplesLost() const { return reader_.SamplesLost(); }
  uint64_t DeadlinesMissed() const { return reader_.DeadlinesMissed(); }

 private:
  UntypedReader reader_;
};

}  // namespace gw::dds
