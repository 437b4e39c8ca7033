#include "tracker/core/ridge_filter.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace gw::tracker {
namespace {

// Sampled Gaussian derivatives of order 0, 1, 2 over +-ceil(3.5 sigma).
void GaussianKernels(double sigma, cv::Mat* g0, cv::Mat* g1, cv::Mat* g2) {
  const int radius = static_cast<int>(std::ceil(3.5 * sigma));
  const int size = 2 * radius + 1;
  g0->create(size, 1, CV_32F);
  g1->create(size, 1, CV_32F);
  g2->create(size, 1, CV_32F);
  double sum = 0;
  for (int i = 0; i < size; ++i)
    sum += std::exp(-0.5 * (i - radius) * (i - radius) / (sigma * sigma));
  for (int i = 0; i < size; ++i) {
    const double x = i - radius;
    const double g = std::exp(-0.5 * x * x / (sigma * sigma)) / sum;
    // cv::sepFilter2D correlates: a kernel k at offset x weights the sample at +x, so the first
    // derivative kernel is +x g / sigma^2 (d/dx of the smoothed image).
    g0->at<float>(i) = static_cast<float>(g);
    g1->at<float>(i) = static_cast<float>(x / (sigma * sigma) * g);
    g2->at<float>(i) = static_cast<float>((x * x / (sigma * sigma) - 1) / (sigma * sigma) * g);
  }
}

}  // namespace

RidgeFilter::RidgeFilter(const gw::config::RidgeFilterConfig& config) : beta_(config.beta()) {
  if (config.sigmas_px().empty()) throw std::invalid_argument("ridge.sigmas_px is empty");
  for (double sigma : config.sigmas_px()) {
    Scale scale{sigma, {}, {}, {}};
    GaussianKernels(sigma, &scale.g0, &scale.g1, &scale.g2);
    scales_.push_back(std::move(scale));
  }
}

void RidgeFilter::Apply(const cv::Mat& attenuation, cv::Mat* strength) {
  CV_Assert(attenuation.type() == CV_32F);
  strength->create(attenuation.size(), CV_32F);
  strength->setTo(0);
  const float inv_two_beta2 = static_cast<float>(1.0 / (2 * beta_ * beta_));
  cv::Mat& dxx = dxx_.View(attenuation.size(), CV_32F);
  cv::Mat& dyy = dyy_.View(attenuation.size(), CV_32F);
  cv::Mat& dxy = dxy_.View(attenuation.size(), CV_32F);
  for (const Scale& s : scales_) {
    cv::sepFilter2D(attenuation, dxx, CV_32F, s.g2, s.g0, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    cv::sepFilter2D(attenuation, dyy, CV_32F, s.g0, s.g2, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    cv::sepFilter2D(attenuation, dxy, CV_32F, s.g1, s.g1, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    const float norm = static_cast<float>(s.sigma_px * s.sigma_px);
    for (int v = 0; v < attenuation.rows; ++v) {
      const float* xx = dxx.ptr<float>(v);
      const float* yy = dyy.ptr<float>(v);
      const float* xy = dxy.ptr<float>(v);
      float* out = strength->ptr<float>(v);
      for (int u = 0; u < attenuation.cols; ++u) {
        const float half_trace = 0.5f * (xx[u] + yy[u]);
        const float half_diff = 0.5f * (xx[u] - yy[u]);
        const float root = std::sqrt(half_diff * half_diff + xy[u] * xy[u]);
        // Eigenvalues ordered by magnitude: lambda2 the larger one.
        const float a = half_trace + root, b = half_trace - root;
        const bool a_larger = std::abs(a) > std::abs(b);
        const float lambda2 = a_larger ? a : b;
        const float lambda1 = a_larger ? b : a;
        // The blob term only lowers the curvature: where the curvature alone cannot beat what
        // another scale gave, the exponential is not needed.
        if (lambda2 >= 0 || norm * -lambda2 <= out[u]) continue;
        const float ratio = lambda1 / lambda2;
        const float value = norm * -lambda2 * std::exp(-ratio * ratio * inv_two_beta2);
        out[u] = std::max(out[u], value);
      }
    }
  }
}

void ToAttenuation(const cv::Mat& frame, cv::Mat* attenuation) {
  CV_Assert(frame.type() == CV_8UC1 || frame.type() == CV_16UC1);
  const double full_scale = frame.type() == CV_8UC1 ? 255.0 : 65535.0;
  // Floor at half a count: a black pixel is "very dense", not infinitely.
  frame.convertTo(*attenuation, CV_32F, 1.0 / full_scale, 0.5 / full_scale);
  cv::log(*attenuation, *attenuation);
  *attenuation *= -1.0;
}

}  // namespace gw::tracker
