#include "learner/learning/policy.h"

#include <random>
#include <stdexcept>
#include <string>

namespace gw::learner {
namespace {

Mlp ActorFor(const PolicySnapshot& s) {
  const std::string error = CheckSnapshot(s);
  if (!error.empty()) throw std::invalid_argument("policy snapshot: " + error);
  std::mt19937_64 unused(0);
  Mlp actor(s.actor_shape, &unused);
  actor.parameters() = s.actor_parameters;
  return actor;
}

}  // namespace

std::string CheckSnapshot(const PolicySnapshot& s) {
  const int o = s.observation_dim(), g = s.goal_dim();
  if (o < 1 || g < 1) return "empty observation or goal normaliser";
  if (s.observation_std.size() != o || s.goal_std.size() != g) return "normaliser sizes differ";
  if (s.actor_shape.input_dim != o + g) {
    return "actor input " + std::to_string(s.actor_shape.input_dim) + " != observation " +
           std::to_string(o) + " + goal " + std::to_string(g);
  }
  if (s.actor_shape.output != OutputActivation::kTanh) return "actor output must be tanh";
  if (s.actor_parameters.size() != s.actor_shape.ParameterCount()) {
    return "actor has " + std::to_string(s.actor_parameters.size()) + " parameters, its shape " +
           std::to_string(s.actor_shape.ParameterCount());
  }
  if (!s.actor_parameters.allFinite() || !s.observation_mean.allFinite() ||
      !s.goal_mean.allFinite() || !s.observation_std.allFinite() || !s.goal_std.allFinite()) {
    return "a non-finite parameter or statistic";
  }
  if ((s.observation_std.array() <= 0).any() || (s.goal_std.array() <= 0).any()) {
    return "a normaliser std <= 0";
  }
  if (!(s.clip > 0)) return "clip must be > 0";
  if (s.action_low.size() != s.actor_shape.output_dim ||
      s.action_high.size() != s.actor_shape.output_dim) {
    return "action limits do not match the actor output";
  }
  if (!(s.action_low.array() < s.action_high.array()).all()) return "action_low >= action_high";
  return "";
}

Policy::Policy(const PolicySnapshot& snapshot) : snapshot_(snapshot), actor_(ActorFor(snapshot)) {
  inv_observation_std_ = snapshot_.observation_std.cwiseInverse();
  inv_goal_std_ = snapshot_.goal_std.cwiseInverse();
  input_.resize(actor_.input_dim(), 1);
  action_.resize(actor_.output_dim());
}

const VectorF& Policy::Act(const Eigen::Ref<const VectorF>& observation,
                           const Eigen::Ref<const VectorF>& goal_input) {
  const int o = snapshot_.observation_dim(), g = snapshot_.goal_dim();
  if (observation.size() != o || goal_input.size() != g) {
    throw std::invalid_argument("Policy::Act: observation/goal size does not match the policy");
  }
  const float c = snapshot_.clip;
  input_.col(0).head(o) =
      ((observation - snapshot_.observation_mean).array() * inv_observation_std_.array())
          .cwiseMax(-c)
          .cwiseMin(c)
          .matrix();
  input_.col(0).tail(g) = ((goal_input - snapshot_.goal_mean).array() * inv_goal_std_.array())
                              .cwiseMax(-c)
                              .cwiseMin(c)
                              .matrix();
  action_ = actor_.Forward(input_).col(0);
  return action_;
}

VectorF Policy::ToPhysical(const Eigen::Ref<const VectorF>& a) const {
  // a * half-range + midpoint: the arithmetic of the ONNX export's last node.
  return a.array() * ((snapshot_.action_high - snapshot_.action_low) * 0.5f).array() +
         ((snapshot_.action_high + snapshot_.action_low) * 0.5f).array();
}

}  // namespace gw::learner
