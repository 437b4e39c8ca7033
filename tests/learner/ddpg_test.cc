// Ddpg's bootstrapped targets and its Polyak averaging against values computed by hand.
//
// The target critic is made a constant: all its weights and biases zero but the output bias c,
// so Q'(o', g, mu'(o', g)) = c for every input (hidden ReLUs output 0). Then the critic's
// target is y = clip(r + d c, return_low, return_high) with d the sampler's discount (gamma^m, 0
// when the goal was reached), which the test writes down per transition. With gamma = 0.9, a
// step reward of -1 and a success reward of +1, the returns lie in [-1 / (1 - 0.9), 0] =
// [-10, 0].
#include "learner/learning/ddpg.h"

#include <gtest/gtest.h>

namespace gw::learner {
namespace {

constexpr EpisodeDims kDims{4, 2, 3, 2};

DdpgSettings SmallSettings() {
  DdpgSettings s;
  s.actor_hidden = {8, 8};
  s.critic_hidden = {8, 8};
  s.gamma = 0.9;
  s.polyak = 0.95;
  s.target_update_every_updates = 1;
  return s;
}

// A batch of four: three steps that did not reach the goal (discount 0.9), then one that did
// (discount 0, reward 0 = -1 + 1).
TransitionBatch FourTransitions() {
  TransitionBatch b;
  b.Resize(kDims, 4);
  b.observations.setRandom();
  b.next_observations.setRandom();
  b.goal_inputs.setRandom();
  b.actions.setRandom();
  b.rewards << -1, -1, -1, 0;
  b.discounts << 0.9f, 0.9f, 0.9f, 0;
  b.terminals << 0, 0, 0, 1;
  return b;
}

// Turns `mlp` into the constant function c.
void MakeConstant(Mlp* mlp, float c) {
  mlp->parameters().setZero();
  const int last = mlp->layer_count() - 1;
  const ptrdiff_t offset = mlp->bias(last).data() - mlp->parameters().data();
  ASSERT_EQ(mlp->bias(last).size(), 1);
  mlp->parameters()[offset] = c;
}

TEST(Ddpg, TargetsAreTheClippedBootstrapOfTheTargetCritic) {
  struct Case {
    float c;
    double target_mean;
  };
  // y per transition, then the mean:
  //   c = -5:  -1 + 0.9 (-5) = -5.5 (three times), 0          -> -16.5 / 4 = -4.125
  //   c = -50: -1 - 45 = -46, clipped to -10 (three times), 0 -> -30 / 4 = -7.5
  //   c = +5:  -1 + 4.5 = 3.5, clipped to 0 (three times), 0  -> 0
  //   c = 0:   -1 (three times), 0                            -> -0.75
  for (const Case& k : {Case{-5, -4.125}, Case{-50, -7.5}, Case{5, 0}, Case{0, -0.75}}) {
    Ddpg ddpg(SmallSettings(), kDims, 7);
    MakeConstant(&ddpg.critic_target(), k.c);
    const UpdateStats stats = ddpg.Update(FourTransitions());
    EXPECT_NEAR(stats.target_mean, k.target_mean, 1e-6) << "c = " << k.c;
  }
}

TEST(Ddpg, TargetNetworksMoveByPolyakAveraging) {
  Ddpg ddpg(SmallSettings(), kDims, 11);
  MakeConstant(&ddpg.critic_target(), -3);  // targets that differ from the online networks
  const VectorF actor_target_before = ddpg.actor_target().parameters();
  ddpg.actor_target().parameters() *= 0.5f;
  const VectorF actor_target_start = ddpg.actor_target().parameters();
  const VectorF critic_target_start = ddpg.critic_target().parameters();
  ASSERT_GT((actor_target_start - actor_target_before).norm(), 0);
  ddpg.Update(FourTransitions());
  // theta' <- 0.95 theta' + 0.05 theta, with theta the online parameters after this update.
  const VectorF expected_actor = 0.95f * actor_target_start + 0.05f * ddpg.actor().parameters();
  const VectorF expected_critic = 0.95f * critic_target_start + 0.05f * ddpg.critic().parameters();
  EXPECT_LT((ddpg.actor_target().parameters() - expected_actor).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT((ddpg.critic_target().parameters() - expected_critic).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(Ddpg, TargetNetworksStayBetweenTargetUpdates) {
  DdpgSettings s = SmallSettings();
  s.target_update_every_updates = 3;
  Ddpg ddpg(s, kDims, 13);
  const VectorF start = ddpg.critic_target().parameters();
  ddpg.Update(FourTransitions());
  ddpg.Update(FourTransitions());
  EXPECT_EQ((ddpg.critic_target().parameters() - start).norm(), 0) << "moved before update 3";
  ddpg.Update(FourTransitions());
  EXPECT_GT((ddpg.critic_target().parameters() - start).norm(), 0) << "did not move at update 3";
}

}  // namespace
}  // namespace gw::learner
