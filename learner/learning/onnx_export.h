// ExportPolicyOnnx: the actor of a policy snapshot as an ONNX model (opset 9), normalisation
// and action scaling included as explicit nodes, so the model maps raw inputs to physical
// actions exactly as Policy::Act() + ToPhysical() do:
//   input  "observation_goal" [batch, observation + goal] (the raw observation, then the raw
//          goal input),
//   Gemm(diag(1/std), -mean/std) -> Clip(-clip, clip)      the input normalisation
//   (Gemm -> Relu) per hidden layer -> Gemm -> Tanh         the actor
//   Gemm(diag((high - low) / 2), (high + low) / 2)           to physical units
//   output "action" [batch, actions].
// Only Gemm, Relu, Tanh and Clip: operators every ONNX runtime, OpenCV's dnn included, has.
#pragma once

#include <filesystem>
#include <string>

#include "learner/learning/policy.h"

namespace gw::learner {

// The serialised model bytes.
std::string PolicyToOnnx(const PolicySnapshot& snapshot, const std::string& doc);
// Written atomically; throws std::runtime_error naming the path.
void ExportPolicyOnnx(const PolicySnapshot& snapshot, const std::filesystem::path& path,
                      const std::string& doc);

}  // namespace gw::learner
