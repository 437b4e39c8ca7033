// CRC-16/CCITT-FALSE (polynomial 0x1021, initial 0xFFFF, no reflection, no final XOR), the
// check of docs/device_protocol.md, section 2. Check value: "123456789" -> 0x29B1.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::manipulator::protocol {

uint16_t Crc16(const uint8_t* data, size_t size, uint16_t crc = 0xFFFF);

}  // namespace gw::manipulator::protocol
