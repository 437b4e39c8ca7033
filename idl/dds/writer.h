// A typed DDS data writer for one wire type (made by Participant::MakeWriter<T>()).
//
// Write() returns false when a reliable writer could not deliver within its profile's
// max_blocking_time (a full reader history): the caller decides whether to drop or retry.
// (Fast DDS 2.9.1 alone also refuses a KEEP_ALL write the moment an acknowledgement it waited
// for arrives; Write() retries those until max_blocking_time, so false keeps its meaning.)
// Every writer has a listener attached (Fast DDS 2.9.1 dereferences a null one on a missed
// deadline) that counts matches and missed deadlines without taking locks of ours.
// Thread-safety: Write() may be called from several threads; the object itself is move-only.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>

namespace gw::dds {

class UntypedWriter {
 public:
  struct Impl;
  explicit UntypedWriter(std::shared_ptr<Impl> impl);
  UntypedWriter(UntypedWriter&&) noexcept;
  UntypedWriter& operator=(UntypedWriter&&) noexcept;
  ~UntypedWriter();

  bool Write(const void* sample);
  int MatchedReaders() const;
  bool WaitForMatchedReaders(int count, std::chrono::milliseconds timeout) const;
  // Blocks until every matched reliable reader acknowledged all samples; false on timeout.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout);
  // Manual liveliness (ActorStatus): tells readers this writer is alive without writing.
  void AssertLiveliness();
  uint64_t DeadlinesMissed() const;

 private:
  std::shared_ptr<Impl> impl_;
};

template <class T>
class Writer {
 public:
  explicit Writer(UntypedWriter writer) : writer_(std::move(writer)) {}

  bool Write(const T& sample) { return writer_.Write(&sample); }
  int MatchedReaders() const { return writer_.MatchedReaders(); }
  bool WaitForMatchedReaders(int count, std::chrono::milliseconds timeout) const {
    return writer_.WaitForMatchedReaders(count, timeout);
  }
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    return writer_.WaitForAcknowledgments(timeout);
  }
  void AssertLiveliness() { writer_.AssertLiveliness(); }
  uint64_t DeadlinesMissed() const { return writer_.DeadlinesMissed(); }

 private:
  UntypedWriter writer_;
};

}  // namespace gw::dds
