#include "sim_core/imaging/fluoroscopy.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

namespace gw::sim {
namespace {

// cv::line's coordinates have the centre of pixel (c, r) at (c, r); CArm::ToPixel's have it at
// (c + 0.5, r + 0.5). Sub-pixel drawing with 4 fractional bits (cv::line's `shift`).
cv::Point ToDrawingPoint(const Eigen::Vector2d& px) {
  return cv::Point(static_cast<int>(std::lround((px.x() - 0.5) * 16)),
                   static_cast<int>(std::lround((px.y() - 0.5) * 16)));
}

// Draws a tube of radius r (mm) between a and b as a thick anti-aliased line, max-combined
// into `target` with value `value` (a union of tubes, not a sum).
void DrawTube(const CArm& carm, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r_mm,
              float value, cv::Mat* target, cv::Mat* scratch) {
  const double px_per_mm = carm.MagnificationAt(0.5 * (a + b)) / carm.geometry().pixel_pitch_mm;
  const int thickness = std::max(1, static_cast<int>(std::lround(2 * r_mm * px_per_mm)));
  scratch->setTo(0);
  cv::line(*scratch, ToDrawingPoint(carm.ToPixel(a)), ToDrawingPoint(carm.ToPixel(b)),
           cv::Scalar(value), thickness, cv::LINE_AA, 4);
  cv::max(*target, *scratch, *target);
}

// Static background structure with peak `amplitude`: soft-tissue blobs (bowel gas is lighter,
// organs denser) and a spine-like column of vertebrae, all smooth at the wire's scale.
cv::Mat AnatomyAttenuation(int width, int height, double amplitude, uint64_t seed) {
  cv::Mat anatomy = cv::Mat::zeros(height, width, CV_32F);
  if (amplitude <= 0) return anatomy;
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ull + 7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double size = std::max(width, height);
  for (int blob = 0; blob < 14; ++blob) {
    const double cu = unit(rng) * width, cv_ = unit(rng) * height;
    const double sigma = (0.06 + 0.18 * unit(rng)) * size;
    const double weight = (unit(rng) < 0.3 ? -0.5 : 1.0) * amplitude * (0.3 + 0.7 * unit(rng));
    for (int v = 0; v < height; ++v) {
      float* row = anatomy.ptr<float>(v);
      for (int u = 0; u < width; ++u) {
        const double d2 = ((u - cu) * (u - cu) + (v - cv_) * (v - cv_)) / (2 * sigma * sigma);
        if (d2 < 12) row[u] += static_cast<float>(weight * std::exp(-d2));
      }
    }
  }
  // Vertebrae: rounded rectangles in a vertical column off-centre, with darker discs between.
  const double column_u = (0.15 + 0.2 * unit(rng)) * width;
  const double column_half_width = 0.08 * size;
  const double pitch = 0.14 * size;
  for (int v = 0; v < height; ++v) {
    float* row = anatomy.ptr<float>(v);
    const double phase = std::fmod(v / pitch + 10.0, 1.0);
    const double body = 0.5 - 0.5 * std::cos(2 * 3.14159265358979323846 * phase);
    for (int u = 0; u < width; ++u) {
      const double x = (u - column_u) / column_half_width;
      if (std::abs(x) < 1.5)
        row[u] += static_cast<float>(amplitude * 0.8 * (0.6 + 0.4 * body) *
                                     std::exp(-std::pow(std::abs(x), 4)));
    }
  }
  cv::GaussianBlur(anatomy, anatomy, cv::Size(0, 0), 0.01 * size + 1);
  return anatomy;
}

}  // namespace

FluoroscopyRenderer::FluoroscopyRenderer(const VesselTree& vessel, const CArm& carm,
                                         FluoroscopyOptions options)
    : carm_(carm), options_(options) {
  const auto& g = carm.geometry();
  static_attenuation_ = AnatomyAttenuation(g.width_px, g.height_px, options_.anatomy_attenuation,
                                           options_.seed) +
                        options_.tissue_attenuation;
  if (options_.contrast) {
    cv::Mat vessels = cv::Mat::zeros(g.height_px, g.width_px, CV_32F);
    cv::Mat scratch(g.height_px, g.width_px, CV_32F);
    for (const Segment& s : vessel.segments()) {
      DrawTube(carm, s.a_mm, s.b_mm, 0.5 * (s.ra_mm + s.rb_mm),
               static_cast<float>(options_.vessel_attenuation), &vessels, &scratch);
    }
    static_attenuation_ += vessels;
  }
  // Heel effect and vignetting as one radial fall-off: 1 at the centre, 1 - heel at a corner.
  heel_.create(g.height_px, g.width_px, CV_32F);
  const double half_diagonal2 = 0.25 * (g.width_px * g.width_px + g.height_px * g.height_px);
  for (int v = 0; v < g.height_px; ++v) {
    float* row = heel_.ptr<float>(v);
    for (int u = 0; u < g.width_px; ++u) {
      const double du = u + 0.5 - 0.5 * g.width_px, dv = v + 0.5 - 0.5 * g.height_px;
      row[u] = static_cast<float>(1.0 - options_.heel_falloff * (du * du + dv * dv) /
                                            half_diagonal2);
    }
  }
  gain_.create(g.height_px, g.width_px, CV_32F);
  cv::RNG gain_rng(options_.seed * 0x94D049BB133111EBull + 3);
  gain_rng.fill(gain_, cv::RNG::NORMAL, 1.0, options_.gain_variation);
  cv::Mat primary;
  cv::exp(-static_attenuation_, primary);
  scatter_photons_ =
      options_.scatter_fraction * options_.photons_per_pixel * cv::mean(primary.mul(heel_))[0];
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
  cv::Mat photons;
  cv::exp(-(static_attenuation_ + wire), photons);  // I / I0
  photons = photons.mul(heel_) * options_.photons_per_pixel + scatter_photons_;
  // Quantum noise: Poisson(lambda) ~ N(lambda, lambda) at these counts.
  cv::RNG rng(options_.seed * 0x9E3779B97F4A7C15ull + frame_index + 1);
  cv::Mat noise(photons.size(), CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat sigma;
  cv::sqrt(photons, sigma);
  photons += noise.mul(sigma);
  cv::GaussianBlur(photons, photons, cv::Size(0, 0), options_.blur_sigma_px);
  photons = photons.mul(gain_);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, options_.read_noise_photons);
  photons += noise;
  photons.convertTo(*frame, CV_8U, 255.0 / (options_.photons_per_pixel + scatter_photons_));
}

}  // namespace gw::sim
