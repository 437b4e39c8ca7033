#include "manipulator_agent/backend/simulated_link.h"

#include <algorithm>
#include <thread>

namespace gw::manipulator {

SimulatedLink::SimulatedLink(const RampMotionSettings& motion, const FirmwareSettings& firmware)
    : start_(std::chrono::steady_clock::now()),
      firmware_(std::make_unique<RampMotionModel>(motion), firmware, 0) {}

int64_t SimulatedLink::NowMs() const {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                               start_)
      .count();
}

void SimulatedLink::TickTo(int64_t now_ms) {
  firmware_.Tick(now_ms);
  const std::vector<uint8_t> out = firmware_.TakeOutput();
  pending_.insert(pending_.end(), out.begin(), out.end());
}

void SimulatedLink::Write(const uint8_t* data, size_t size) {
  const int64_t now = NowMs();
  TickTo(now);
  firmware_.Receive(data, size, now);
  const std::vector<uint8_t> out = firmware_.TakeOutput();
  pending_.insert(pending_.end(), out.begin(), out.end());
}

size_t SimulatedLink::Read(uint8_t* data, size_t capacity, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (true) {
    TickTo(NowMs());
    if (read_at_ < pending_.size()) {
      const size_t n = std::min(capacity, pending_.size() - read_at_);
      std::copy(pending_.begin() + static_cast<std::ptrdiff_t>(read_at_),
                pending_.begin() + static_cast<std::ptrdiff_t>(read_at_ + n), data);
      read_at_ += n;
      if (read_at_ == pending_.size()) {
        pending_.clear();
        read_at_ = 0;
      }
      return n;
    }
    if (std::chrono::steady_clock::now() >= deadline) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace gw::manipulator
