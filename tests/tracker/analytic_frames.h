// Frames drawn from closed forms, for the tracker's tests: a wire of known centreline, radius
// and attenuation (a flat-topped tube with round ends, edges blurred by a Gaussian of
// blur_px: the exact profile 0.5 (1 + erf((r - d) / (sqrt 2 blur)))), optional wide vessels,
// and Gaussian noise, as -log intensity would make them.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

namespace gw::tracker::testing {

inline double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0;
  return (p - (a + t * d)).norm();
}

inline double DistanceToPolyline(const Eigen::Vector2d& p,
                                 const std::vector<Eigen::Vector2d>& line) {
  double best = 1e9;
  for (size_t k = 1; k < line.size(); ++k)
    best = std::min(best, DistanceToSegment(p, line[k - 1], line[k]));
  return best;
}

struct Tube {
  std::vector<Eigen::Vector2d> centreline_px;  // pixel coordinates (centre of (0,0) at 0.5)
  double radius_px;
  double attenuation;
};

// An 8-bit frame: I = 230 exp(-(0.3 + sum of tubes)) + noise.
inline cv::Mat RenderAnalytic(int width, int height, const std::vector<Tube>& tubes, double blur_px,
                              double noise_counts, uint64_t seed) {
  cv::Mat frame(height, width, CV_8UC1);
  cv::RNG rng(seed);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector2d p(u + 0.5, v + 0.5);
      double attenuation = 0.3;
      for (const Tube& tube : tubes) {
        const double d = DistanceToPolyline(p, tube.centreline_px);
        attenuation += tube.attenuation * 0.5 *
                       (1 + std::erf((tube.radius_px - d) / (std::sqrt(2.0) * blur_px)));
      }
      const double value = 230 * std::exp(-attenuation) + rng.gaussian(noise_counts);
      frame.at<uint8_t>(v, u) = cv::saturate_cast<uint8_t>(value);
    }
  }
  return frame;
}

}  // namespace gw::tracker::testing
