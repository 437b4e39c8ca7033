// ActionSource: what chooses the testbench's actions. The testbench runs a policy from a
// checkpoint or from the learner's PolicyWeights (our own forward pass, PolicyActionSource) or
// the exported policy.onnx (OpenCV dnn, onnx_action_source.h); all map an observation and a goal
// input to the deterministic action in [-1, 1]^A, as the evaluation episodes of training do.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "learner/learning/policy.h"

namespace gw::actor {

class ActionSource {
 public:
  virtual ~ActionSource() = default;
  // The deterministic action in [-1, 1]^A.
  virtual gw::learner::VectorF Act(const gw::learner::VectorF& observation,
                                   const gw::learner::VectorF& goal_input) = 0;
  // The policy version that acts (PolicyWeights.version; -1 when a file does not say).
  virtual int64_t version() const = 0;
  virtual int input_dim() const = 0;  // observation + goal input
  // For logs and the report: "checkpoint FILE v12", "policy.onnx", "live v40".
  virtual std::string description() const = 0;
};

// A PolicySnapshot run by our own forward pass.
class PolicyActionSource : public ActionSource {
 public:
  PolicyActionSource(const gw::learner::PolicySnapshot& snapshot, std::string description)
      : policy_(snapshot), description_(std::move(description)) {}

  gw::learner::VectorF Act(const gw::learner::VectorF& observation,
                           const gw::learner::VectorF& goal_input) override {
    return policy_.Act(observation, goal_input);
  }
  int64_t version() const override { return policy_.version(); }
  int input_dim() const override {
    return policy_.snapshot().observation_dim() + policy_.snapshot().goal_dim();
  }
  std::string description() const override { return description_; }

 private:
  gw::learner::Policy policy_;
  std::string description_;
};

}  // namespace gw::actor
