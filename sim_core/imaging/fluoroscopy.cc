#include "sim_core/imaging/fluoroscopy.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace gw::sim {
namespace {

cv::Point ToPoint(const Eigen::Vector2d& px) {
  // Sub-pixel drawing with 4 fractional bits (cv::line's `shift`).
  return cv::Point(static_cast<int>(std::lround(px.x() * 16)),
                   static_cast<int>(std::lround(px.y() * 16)));
}

// Draws a tube of radius r (mm) between a and b as a thick anti-aliased line, max-combined
// into `target` with value `value` (a union of tubes, not a sum).
void DrawTube(const CArm& carm, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r_mm,
              float value, cv::Mat* target, cv::Mat* scratch) {
  const double px_per_mm = carm.MagnificationAt(0.5 * (a + b)) / carm.geometry().pixel_pitch_mm;
  const int thickness = std::max(1, static_cast<int>(std::lround(2 * r_mm * px_per_mm)));
  scratch->setTo(0);
  cv::line(*scratch, ToPoint(carm.ToPixel(a)), ToPoint(carm.ToPixel(b)), cv::Scalar(value),
           thickness, cv::LINE_AA, 4);
  cv::max(*target, *scratch, *target);
}

}  // namespace

FluoroscopyRenderer::FluoroscopyRenderer(const VesselTree& vessel, const CArm& carm,
                                         FluoroscopyOptions options)
    : carm_(carm), options_(options) {
  const auto& g = carm.geometry();
  vessel_attenuation_ = cv::Mat::zeros(g.height_px, g.width_px, CV_32F);
  if (!options_.contrast) return;
  cv::Mat scratch(g.height_px, g.width_px, CV_32F);
  for (const Segment& s : vessel.segments()) {
    DrawTube(carm, s.a_mm, s.b_mm, 0.5 * (s.ra_mm + s.rb_mm),
             static_cast<float>(options_.vessel_attenuation), &vessel_attenuation_, &scratch);
  }
}

void FluoroscopyRenderer::Render(const std::vector<Eigen::Vector3d>& wire_mm, double wire_radius_mm,
                                 uint64_t frame_index, cv::Mat* frame) const {
  const auto& g = carm_.geometry();
  cv::Mat wire = cv::Mat::zeros(g.height_px, g.width_px, CV_32F);
  cv::Mat scratch(g.height_px, g.width_px, CV_32F);
  for (size_t k = 0; k + 1 < wire_mm.size(); ++k) {
    DrawTube(carm_, wire_mm[k], wire_mm[k + 1], wire_radius_mm,
             static_cast<float>(options_.wire_attenuation), &wire, &scratch);
  }
  cv::Mat attenuation = vessel_attenuation_ + wire + options_.tissue_attenuation;
  cv::Mat intensity;
  cv::exp(-attenuation, intensity);  // I / I0
  // Photon noise: Poisson(lambda) ~ N(lambda, lambda) at these counts.
  cv::Mat photons = intensity * options_.photons_per_pixel;
  cv::Mat noise(photons.size(), CV_32F);
  cv::RNG rng(options_.seed * 0x9E3779B97F4A7C15ull + frame_index + 1);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat sigma;
  cv::sqrt(photons, sigma);
  photons += noise.mul(sigma);
  cv::GaussianBlur(photons, photons, cv::Size(0, 0), options_.blur_sigma_px);
  photons.convertTo(*frame, CV_8U, 255.0 / options_.photons_per_pixel);
}

}  // namespace gw::sim
