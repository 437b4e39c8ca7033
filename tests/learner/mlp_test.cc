// Mlp and Adam: analytic gradients against central finite differences (in double precision
// arithmetic on the float network's own parameters), dL/dx likewise, and Adam minimising a
// quadratic to its known minimum.
#include "learner/learning/mlp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "learner/learning/adam.h"

namespace gw::learner {
namespace {

// L = sum_ij c_ij * y_ij for fixed random c: dL/dy = c.
double Loss(Mlp& net, const MatrixF& x, const MatrixF& c) {
  return (net.Forward(x).cast<double>().array() * c.cast<double>().array()).sum();
}

void CheckGradients(OutputActivation output) {
  std::mt19937_64 rng(7);
  Mlp net({5, {8, 6}, 3, output}, &rng);
  // Biases away from zero so no ReLU sits at its kink for the probe inputs.
  net.parameters() += VectorF::Constant(net.parameters().size(), 0.05f);
  const MatrixF x = MatrixF::Random(5, 4);
  const MatrixF c = MatrixF::Random(3, 4);
  net.Forward(x);
  VectorF grad;
  MatrixF dx;
  net.Backward(c, &grad, &dx);
  ASSERT_EQ(grad.size(), net.parameters().size());

  const float h = 1e-2f;  // float network: a larger step keeps round-off below truncation
  int checked = 0;
  for (Eigen::Index i = 0; i < net.parameters().size(); i += 3) {
    const float saved = net.parameters()[i];
    net.parameters()[i] = saved + h;
    const double up = Loss(net, x, c);
    net.parameters()[i] = saved - h;
    const double down = Loss(net, x, c);
    net.parameters()[i] = saved;
    const double numeric = (up - down) / (2 * h);
    EXPECT_NEAR(grad[i], numeric, 2e-3 + 2e-2 * std::abs(numeric)) << "parameter " << i;
    ++checked;
  }
  EXPECT_GT(checked, 30);
  for (int r = 0; r < 5; ++r) {
    for (int col = 0; col < 4; ++col) {
      MatrixF xp = x, xm = x;
      xp(r, col) += h;
      xm(r, col) -= h;
      const double numeric = (Loss(net, xp, c) - Loss(net, xm, c)) / (2 * h);
      EXPECT_NEAR(dx(r, col), numeric, 2e-3 + 2e-2 * std::abs(numeric));
    }
  }
}

TEST(Mlp, GradientsMatchFiniteDifferencesLinearOutput) {
  CheckGradients(OutputActivation::kLinear);
}
TEST(Mlp, GradientsMatchFiniteDifferencesTanhOutput) { CheckGradients(OutputActivation::kTanh); }

TEST(Mlp, ShapeAndInitialisation) {
  std::mt19937_64 rng(1);
  const MlpShape shape{34 + 2, {256, 256, 256}, 2, OutputActivation::kTanh};
  Mlp net(shape, &rng);
  EXPECT_EQ(net.parameters().size(), 36 * 256 + 256 + 2 * (256 * 256 + 256) + 256 * 2 + 2);
  EXPECT_EQ(net.layer_count(), 4);
  // Glorot-uniform bound of the first layer, zero biases.
  const float bound = std::sqrt(6.0f / (36 + 256));
  EXPECT_LE(net.weight(0).cwiseAbs().maxCoeff(), bound);
  EXPECT_GT(net.weight(0).cwiseAbs().maxCoeff(), 0.9f * bound);
  EXPECT_EQ(net.bias(0).cwiseAbs().maxCoeff(), 0.0f);
  const MatrixF y = net.Forward(MatrixF::Random(36, 10));
  EXPECT_LE(y.cwiseAbs().maxCoeff(), 1.0f);
  // The same seed gives the same network; a copy computes the same outputs.
  std::mt19937_64 rng2(1);
  Mlp again(shape, &rng2);
  EXPECT_EQ(again.parameters(), net.parameters());
  Mlp copy = net;
  const MatrixF x = MatrixF::Random(36, 3);
  EXPECT_EQ(copy.Forward(x), net.Forward(x));
}

TEST(Mlp, RejectsWrongInputWidth) {
  std::mt19937_64 rng(1);
  Mlp net({4, {8}, 1, OutputActivation::kLinear}, &rng);
  EXPECT_THROW(net.Forward(MatrixF::Zero(5, 1)), std::invalid_argument);
}

TEST(Adam, MinimisesAQuadratic) {
  // f(p) = sum (p - target)^2 from 0: Adam must end at the target.
  VectorF p = VectorF::Zero(4), target(4);
  target << 1, -2, 0.5, 3;
  Adam adam(4, 0.05);
  for (int i = 0; i < 3000; ++i) {
    const VectorF grad = 2 * (p - target);
    adam.Step(grad, &p);
  }
  EXPECT_LT((p - target).cwiseAbs().maxCoeff(), 1e-3f);
  EXPECT_EQ(adam.state().steps, 3000);
  // The first step moves every coordinate by the learning rate (bias correction).
  VectorF q = VectorF::Zero(4);
  Adam fresh(4, 0.01);
  fresh.Step(2 * (q - target), &q);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(std::abs(q[i]), 0.01f, 1e-5f);
}

}  // namespace
}  // namespace gw::learner
