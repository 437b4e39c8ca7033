// The CRC-32 of PolicyWeights.parameters: the learner stamps it into PolicyWeights.crc32 over
// the parameters' raw bytes, and every reader refuses weights whose CRC does not match.
#pragma once

#include <cstdint>

#include "gw_rl.h"

namespace gw::dds {

uint32_t PolicyWeightsCrc(const gw::rl::v2::PolicyWeights& weights);

}  // namespace gw::dds
