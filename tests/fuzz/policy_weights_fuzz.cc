// Fuzz target: an actor's check of PolicyWeights from serialised bytes (FromPolicyWeights: CRC,
// layout, sizes, the snapshot's own checks), and the policy built from what it accepts, run
// once. Input: [flags u8][CDR bytes]; flags bit 0 recomputes the CRC after deserialising, so
// the layout checks behind it are reached.
#include <cstddef>
#include <cstdint>

#include "gw_rlPubSubTypes.h"
#include "idl/dds/policy_weights_crc.h"
#include "learner/learning/policy.h"
#include "learner/wire/policy_weights.h"
#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/wire_sample.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gw::fuzz::FuzzInput input(data, size);
  const uint8_t flags = input.Byte();
  gw::rl::v2::PolicyWeights weights;
  if (!gw::fuzz::Deserialize<gw::rl::v2::PolicyWeightsPubSubType>(input.Rest(), &weights)) {
    return 0;
  }
  if (flags & 1) weights.crc32(gw::dds::PolicyWeightsCrc(weights));
  gw::learner::PolicySnapshot snapshot;
  if (!gw::learner::FromPolicyWeights(weights, &snapshot).empty()) return 0;
  // Accepted: an actor builds the policy and acts with it.
  gw::learner::Policy policy(snapshot);
  const gw::learner::VectorF action =
      policy.Act(gw::learner::VectorF::Zero(snapshot.observation_mean.size()),
                 gw::learner::VectorF::Zero(snapshot.goal_mean.size()));
  if (action.size() != snapshot.action_low.size()) __builtin_trap();
  return 0;
}
