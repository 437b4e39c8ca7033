// PolicySnapshot <-> gw::rl::v2::PolicyWeights: the actor network as the learner publishes it.
//
// layout_id names the architecture the receiver must build: "gwnav-mlp-tanh:<w0>-<w1>-...-<wL>"
// (layer widths, input first). layout lists every tensor: "actor/<l>/weight" with shape
// [in, out] (Eigen's column-major out x in matrix, read row-major) and "actor/<l>/bias" [out],
// at its offset in parameters. The normalisers carry mean, std (already floored) and the clip;
// crc32 covers the parameters (idl/dds/policy_weights_crc.h).
#pragma once

#include <string>

#include "gw_rl.h"
#include "learner/learning/policy.h"

namespace gw::learner {

gw::rl::v2::PolicyWeights ToPolicyWeights(const PolicySnapshot& snapshot);

// Fills *snapshot from a received sample. Returns what is wrong (CRC, layout, sizes, or what
// CheckSnapshot finds), empty if the sample is usable; *snapshot is only written when it is.
std::string FromPolicyWeights(const gw::rl::v2::PolicyWeights& weights, PolicySnapshot* snapshot);

}  // namespace gw::learner
