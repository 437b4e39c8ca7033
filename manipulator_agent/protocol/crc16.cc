#include "manipulator_agent/protocol/crc16.h"

namespace gw::manipulator::protocol {

// Bitwise, a byte at a time: frames are 72 bytes at most, so a table buys nothing, and a
// firmware author can compare this loop with their own line by line.
uint16_t Crc16(const uint8_t* data, size_t size, uint16_t crc) {
  for (size_t i = 0; i < size; ++i) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

}  // namespace gw::manipulator::protocol
