// A policy that pushes the wire straight in at 8 mm/s and never turns, whatever it sees (zero
// weights, the output layer's bias atanh(0.8)), exported as the learner exports a trained one:
// the --policy FILE of gw-testbench in tests of the loop, where the policy is not what is tested.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "learner/learning/onnx_export.h"
#include "learner/learning/policy.h"

namespace gw::testing {

inline constexpr double kPushFraction = 0.8;  // of the task's 10 mm/s

// Writes DIR/push.onnx (policy version 7) and returns its path.
inline std::string WritePushPolicy(const std::string& dir) {
  gw::learner::PolicySnapshot s;
  const int observation = 37, goal = 2;  // the default task's observation and goal input
  s.version = 7;
  s.actor_shape = {observation + goal, {16}, 2, gw::learner::OutputActivation::kTanh};
  s.actor_parameters = gw::learner::VectorF::Zero(s.actor_shape.ParameterCount());
  s.actor_parameters[s.actor_parameters.size() - 1] = static_cast<float>(std::atanh(kPushFraction));
  s.observation_mean = gw::learner::VectorF::Zero(observation);
  s.observation_std = gw::learner::VectorF::Ones(observation);
  s.goal_mean = gw::learner::VectorF::Zero(goal);
  s.goal_std = gw::learner::VectorF::Ones(goal);
  s.action_low = gw::learner::VectorF(2);
  s.action_low << -6.28f, -10.0f;
  s.action_high = -s.action_low;
  gw::learner::Policy check(s);  // the layout guess above, checked: (0, 0.8) for any input
  const gw::learner::VectorF a =
      check.Act(gw::learner::VectorF::Ones(observation), gw::learner::VectorF::Ones(goal));
  if (std::abs(a[0]) > 1e-6 || std::abs(a[1] - kPushFraction) > 1e-5)
    throw std::runtime_error("the push policy does not push");
  const std::string path = dir + "/push.onnx";
  gw::learner::ExportPolicyOnnx(s, path, "gwnav actor, policy version 7");
  return path;
}

}  // namespace gw::testing
