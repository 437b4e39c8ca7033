#include "idl/dds/policy_weights_crc.h"

#include "deploy/runtime/crc32.h"

namespace gw::dds {

uint32_t PolicyWeightsCrc(const gw::rl::v2::PolicyWeights& weights) {
  const auto& parameters = weights.parameters();
  return gw::deploy::Crc32(parameters.data(), parameters.size() * sizeof(float));
}

}  // namespace gw::dds
