// CRC-32 over raw bytes (IEEE 802.3 polynomial 0xEDB88320, reflected), computed by zlib: the
// checksum of checkpoint files and of PolicyWeights parameters (idl/dds/policy_weights_crc.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::deploy {

// CRC of `bytes` bytes at `data`, continuing from `crc` (0 to start; a previous result to go on
// across pieces).
uint32_t Crc32(const void* data, size_t bytes, uint32_t crc = 0);

}  // namespace gw::deploy
