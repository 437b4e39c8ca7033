#include "idl/dds/policy_weights_crc.h"

#include <gtest/gtest.h>

namespace {

TEST(PolicyWeightsCrc, ChangesWithOneFlippedParameter) {
  gw::rl::v2::PolicyWeights weights;
  weights.parameters({1.0f, 2.0f, 3.0f});
  const uint32_t crc = gw::dds::PolicyWeightsCrc(weights);
  weights.parameters()[1] = 2.0000002f;
  EXPECT_NE(gw::dds::PolicyWeightsCrc(weights), crc);
}

}  // namespace
