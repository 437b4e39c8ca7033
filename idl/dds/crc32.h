// CRC-32 (IEEE 802.3 polynomial 0xEDB88320, reflected, as zlib's crc32) for PolicyWeights:
// the learner stamps PolicyWeights.crc32 over the raw bytes of `parameters`, and every reader
// refuses weights whose CRC does not match.
#pragma once

#include <cstddef>
#include <cstdint>

#include "gw_rl.h"

namespace gw::dds {

uint32_t Crc32(const void* data, size_t bytes, uint32_t crc = 0);

// CRC of PolicyWeights.parameters, as stored in PolicyWeights.crc32.
uint32_t PolicyWeightsCrc(const gw::rl::v1::PolicyWeights& weights);

}  // namespace gw::dds
