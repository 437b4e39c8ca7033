// Reading a fuzzer's bytes as a harness's choices: a byte, a number, the rest. Past the end every
// read gives zeros, so each input is a valid run of the harness.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace gw::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  uint8_t Byte() { return offset_ < size_ ? data_[offset_++] : 0; }
  uint16_t U16() { return static_cast<uint16_t>(Byte() | (Byte() << 8)); }
  // Up to `n` bytes (fewer at the end).
  std::string_view Take(size_t n) {
    const size_t k = n < remaining() ? n : remaining();
    std::string_view out(reinterpret_cast<const char*>(data_ + offset_), k);
    offset_ += k;
    return out;
  }
  std::string_view Rest() { return Take(remaining()); }
  size_t remaining() const { return size_ - offset_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t offset_ = 0;
};

}  // namespace gw::fuzz
