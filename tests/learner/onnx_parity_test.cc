// ONNX export: the exported actor, loaded by OpenCV's dnn module, gives the actions of our own
// forward pass (normalisation, clipping and scaling included) within 1e-5.
#include <gtest/gtest.h>

#include <opencv2/dnn.hpp>

#include "learner/learning/onnx_export.h"
#include "learner/learning/policy.h"
#include "tests/support/child_process.h"

namespace gw::learner {
namespace {

PolicySnapshot RandomSnapshot(std::mt19937_64* rng, const std::vector<int>& hidden) {
  PolicySnapshot s;
  const int o = 34, g = 2;
  s.version = 42;
  s.actor_shape = {o + g, hidden, 2, OutputActivation::kTanh};
  Mlp actor(s.actor_shape, rng);
  s.actor_parameters = actor.parameters();
  // Biases too, so no node is trivially zero.
  s.actor_parameters += 0.05f * VectorF::Random(s.actor_parameters.size());
  s.observation_mean = 0.3f * VectorF::Random(o);
  s.observation_std = (VectorF::Random(o).array().abs() + 0.05f).matrix();
  s.goal_mean = 0.2f * VectorF::Random(g);
  s.goal_std = (VectorF::Random(g).array().abs() + 0.1f).matrix();
  s.clip = 5;
  s.action_low = VectorF(2);
  s.action_low << -6.28f, -10.0f;
  s.action_high = -s.action_low;
  return s;
}

void ExpectParity(const std::vector<int>& hidden) {
  std::mt19937_64 rng(5);
  const PolicySnapshot snapshot = RandomSnapshot(&rng, hidden);
  const std::filesystem::path path =
      std::filesystem::path(gw::testing::MakeTempDir("onnx")) / "actor.onnx";
  ExportPolicyOnnx(snapshot, path, "test");
  cv::dnn::Net net = cv::dnn::readNetFromONNX(path.string());
  ASSERT_FALSE(net.empty());
  Policy policy(snapshot);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    // Some inputs far outside the normaliser's range, so the clip is exercised.
    const float spread = trial % 5 == 0 ? 10.0f : 1.0f;
    const VectorF obs = spread * VectorF::Random(34), goal = VectorF::Random(2);
    const VectorF ours = policy.ToPhysical(policy.Act(obs, goal));
    cv::Mat input(1, 36, CV_32F);
    for (int i = 0; i < 34; ++i) input.at<float>(0, i) = obs[i];
    for (int i = 0; i < 2; ++i) input.at<float>(0, 34 + i) = goal[i];
    net.setInput(input);
    const cv::Mat out = net.forward();
    ASSERT_EQ(out.total(), 2u);
    for (int k = 0; k < 2; ++k) {
      worst = std::max(worst, std::abs(static_cast<double>(out.at<float>(0, k)) - ours[k]));
    }
  }
  EXPECT_LT(worst, 1e-5) << "largest difference between OpenCV dnn and our forward pass";
}

TEST(OnnxExport, OpenCvDnnMatchesOurForwardPass) { ExpectParity({256, 256, 256}); }
TEST(OnnxExport, OpenCvDnnMatchesOurForwardPassSmallNetwork) { ExpectParity({16}); }

TEST(OnnxExport, RefusesAnInconsistentSnapshot) {
  std::mt19937_64 rng(5);
  PolicySnapshot s = RandomSnapshot(&rng, {8});
  s.goal_std[0] = 0;
  EXPECT_THROW(PolicyToOnnx(s, ""), std::invalid_argument);
}

}  // namespace
}  // namespace gw::learner
