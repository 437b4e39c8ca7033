// C-arm projection against its closed form, and the synthetic fluoroscopy's contrast, noise
// and determinism.
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "sim_core/anatomy/porcine_liver.h"
#include "sim_core/imaging/carm.h"
#include "sim_core/imaging/fluoroscopy.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

TEST(CArm, PerspectiveProjectionMatchesItsClosedForm) {
  CArmGeometry g;  // SID 1200, SOD 800: magnification 1.5 at the isocentre
  const CArm carm(g);
  EXPECT_DOUBLE_EQ(carm.magnification(), 1.5);
  const Vec3 p(10, 0, -20);
  EXPECT_NEAR(carm.ProjectToDetector(p).x(), 15.0, 1e-12);
  EXPECT_NEAR(carm.ProjectToDetector(p).y(), -30.0, 1e-12);
  EXPECT_NEAR(carm.ToIsocenterMm(p).x(), 10.0, 1e-12);
  // 100 mm nearer the detector: magnification SID / (SOD + 100).
  const Vec3 deeper(10, 100, 0);
  EXPECT_NEAR(carm.ProjectToDetector(deeper).x(), 10.0 * 1200.0 / 900.0, 1e-12);
  // The isocentre lands on the image centre; cranial is up.
  EXPECT_NEAR(carm.ToPixel(Vec3::Zero()).x(), g.width_px / 2.0, 1e-12);
  EXPECT_LT(carm.ToPixel(Vec3(0, 0, 10)).y(), carm.ToPixel(Vec3::Zero()).y());
  // An LAO view of 90 deg sees depth (y) horizontally.
  CArmGeometry lao = g;
  lao.lao_deg = 90;
  EXPECT_NEAR(CArm(lao).ToIsocenterMm(Vec3(0, 10, 0)).x(), 10.0 * 1200.0 / 800.0 / 1.5, 1e-9);
  // Depth runs from the source to the detector: +y in the AP view, -x at LAO 90 deg.
  EXPECT_NEAR(carm.DepthMm(deeper), 100.0, 1e-12);
  EXPECT_NEAR(carm.DepthMm(p), 0.0, 1e-12);
  EXPECT_NEAR(CArm(lao).DepthMm(Vec3(-7, 3, 5)), 7.0, 1e-12);
}

TEST(CArm, EveryPointOfAPixelsRayProjectsOntoThatPixel) {
  CArmGeometry g;
  g.lao_deg = 30;
  g.isocenter_mm = Vec3(5, -3, 12);
  const CArm carm(g);
  EXPECT_NEAR((carm.SourceMm() - g.isocenter_mm).norm(), g.source_to_isocenter_mm, 1e-9);
  EXPECT_NEAR((carm.DetectorPointMm(Eigen::Vector2d(256, 256)) - carm.SourceMm()).norm(),
              g.source_to_image_mm, 1e-9);
  for (const Eigen::Vector2d& px :
       {Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(300.25, 17.0), Eigen::Vector2d(511.5, 400.0)}) {
    const Vec3 s = carm.SourceMm(), d = carm.DetectorPointMm(px);
    for (double t : {0.5, 0.66, 0.8, 1.0}) {
      EXPECT_LT((carm.ToPixel(s + t * (d - s)) - px).norm(), 1e-9) << "t = " << t;
    }
  }
}

double MeanAround(const cv::Mat& frame, const Eigen::Vector2d& px, int r) {
  const cv::Rect box(static_cast<int>(px.x()) - r, static_cast<int>(px.y()) - r, 2 * r + 1,
                     2 * r + 1);
  return cv::mean(frame(box))[0];
}

TEST(Fluoroscopy, WireIsDarkerThanContrastDarkerThanTissueAndNoiseIsSeeded) {
  const VesselTree tube(testing::StraightTube(4.0));
  const CArm carm(CArmGeometry{});
  const FluoroscopyRenderer renderer(tube, carm, FluoroscopyOptions{});
  const std::vector<Vec3> wire = {Vec3(0, 0, -40), Vec3(0, 0, 0), Vec3(0, 0, 20)};
  cv::Mat a, b, c;
  renderer.Render(wire, 0.445, 1, &a);
  renderer.Render(wire, 0.445, 1, &b);
  renderer.Render(wire, 0.445, 2, &c);
  ASSERT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);  // same frame index: identical
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);   // another index: other noise
  const double on_wire = MeanAround(a, carm.ToPixel(Vec3(0, 0, -10)), 1);
  const double in_vessel = MeanAround(a, carm.ToPixel(Vec3(2.5, 0, -10)), 1);
  const double tissue = MeanAround(a, carm.ToPixel(Vec3(30, 0, -10)), 3);
  EXPECT_LT(on_wire + 20, in_vessel);
  EXPECT_LT(in_vessel + 20, tissue);
  if (const char* dir = std::getenv("GWNAV_PICTURE_DIR")) {
    const VesselTree liver(PorcineLiverV1());
    const FluoroscopyRenderer liver_renderer(liver, carm, FluoroscopyOptions{});
    cv::Mat frame;
    liver_renderer.Render({Vec3(0, 0, -60), Vec3(0, 0, -20), Vec3(-8, 0, 10)}, 0.445, 0, &frame);
    cv::imwrite(std::string(dir) + "/fluoroscopy_liver.png", frame);
  }
}

}  // namespace
}  // namespace gw::sim
