#include "tracker/core/wire_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#include "tracker/core/skeleton_graph.h"

namespace gw::tracker {
namespace {

// Bilinear sample of a CV_32F image at pixel coordinates (centre of pixel (0,0) at (0.5, 0.5)),
// clamped to the image.
float Sample(const cv::Mat& image, const Eigen::Vector2d& px) {
  const double x = std::clamp(px.x() - 0.5, 0.0, image.cols - 1.001);
  const double y = std::clamp(px.y() - 0.5, 0.0, image.rows - 1.001);
  const int u = static_cast<int>(x), v = static_cast<int>(y);
  const double fx = x - u, fy = y - v;
  const float* r0 = image.ptr<float>(v);
  const float* r1 = image.ptr<float>(std::min(v + 1, image.rows - 1));
  const int u1 = std::min(u + 1, image.cols - 1);
  return static_cast<float>((1 - fy) * ((1 - fx) * r0[u] + fx * r0[u1]) +
                            fy * ((1 - fx) * r1[u] + fx * r1[u1]));
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// "13.58": for the reasons a frame gives.
std::string Decimals(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

double PolylineLength(const std::vector<Eigen::Vector2d>& points) {
  double length = 0;
  for (size_t k = 1; k < points.size(); ++k) length += (points[k] - points[k - 1]).norm();
  return length;
}

// Points every `spacing` along the polyline from its first point, at most max_points, never
// past its end (as sim_core's ResamplePolyline).
std::vector<Eigen::Vector2d> Resample(const std::vector<Eigen::Vector2d>& polyline, double spacing,
                                      int max_points) {
  std::vector<Eigen::Vector2d> out;
  if (polyline.empty()) return out;
  out.push_back(polyline.front());
  double next = spacing, walked = 0;
  for (size_t k = 1; k < polyline.size() && static_cast<int>(out.size()) < max_points; ++k) {
    const double segment = (polyline[k] - polyline[k - 1]).norm();
    while (segment > 0 && walked + segment >= next && static_cast<int>(out.size()) < max_points) {
      const double t = (next - walked) / segment;
      out.push_back(polyline[k - 1] + t * (polyline[k] - polyline[k - 1]));
      next += spacing;
    }
    walked += segment;
  }
  return out;
}

}  // namespace

WireTracker::WireTracker(const gw::config::TrackerConfig& config)
    : config_(config),
      plane_(config),
      ridge_(config.ridge()),
      tip_filter_(config.tip_filter()),
      wire_radius_px_(0.5 * config.wire_diameter_mm() * plane_.px_per_mm()) {
  // The search window's margin around the last wire: the tip may move a whole gate, the ridge
  // filter needs its support, and the insertion its search radius.
  double max_sigma_px = 0;
  for (double sigma : config_.ridge().sigmas_px()) max_sigma_px = std::max(max_sigma_px, sigma);
  search_margin_px_ = tip_filter_.gate_mm() * plane_.px_per_mm() + 4 * max_sigma_px +
                      config_.insertion_search_radius_px();
}

void WireTracker::Reset() {
  tip_filter_ = TipFilter(config_.tip_filter());
  result_ = TrackResult{};
}

void WireTracker::Fail(std::string reason) {
  result_.tip_valid = false;
  result_.points_mm.clear();
  result_.reason = std::move(reason);
}

cv::Rect WireTracker::SearchWindow(const cv::Size& size) const {
  const cv::Rect full(0, 0, size.width, size.height);
  // Only a wire that was believed is followed: after a frame without a valid tip (noise, a
  // gated jump) its wire may be anywhere, and a window around it could cut the real one off.
  const std::vector<Eigen::Vector2d>& last_wire_px = result_.wire_px;  // the previous frame's
  if (!tip_filter_.tracking() || !result_.tip_valid || last_wire_px.empty()) return full;
  double lo_u = plane_.insertion_px().x(), hi_u = lo_u;
  double lo_v = plane_.insertion_px().y(), hi_v = lo_v;
  for (const auto& p : last_wire_px) {
    lo_u = std::min(lo_u, p.x()), hi_u = std::max(hi_u, p.x());
    lo_v = std::min(lo_v, p.y()), hi_v = std::max(hi_v, p.y());
  }
  const double m = search_margin_px_;
  const cv::Rect window(static_cast<int>(std::floor(lo_u - m)),
                        static_cast<int>(std::floor(lo_v - m)),
                        static_cast<int>(std::ceil(hi_u - lo_u + 2 * m)),
                        static_cast<int>(std::ceil(hi_v - lo_v + 2 * m)));
  return window & full;
}

const TrackResult& WireTracker::Track(const cv::Mat& frame) {
  CV_Assert(frame.type() == CV_8UC1 || frame.type() == CV_16UC1);
  // The window comes from the previous frame's result, before it is replaced.
  const cv::Rect window = SearchWindow(frame.size());
  const uint64_t frame_index = result_.frame_index + 1;
  result_ = TrackResult{};
  result_.frame_index = frame_index;
  const std::optional<Eigen::Vector2d> prediction = tip_filter_.Predict();
  // Every way a frame fails to give a tip: no points, the reason, a miss for the filter.
  auto reject = [&](std::string reason) -> const TrackResult& {
    Fail(std::move(reason));
    tip_filter_.Miss();
    return result_;
  };

  double lo = 0, hi = 0;
  cv::minMaxLoc(frame, &lo, &hi);
  const double counts = frame.type() == CV_8UC1 ? 1.0 : 257.0;  // one 8-bit count
  if (hi - lo < 4 * counts) {
    return reject("flat frame (every pixel within " +
                  std::to_string(static_cast<int>((hi - lo) / counts)) +
                  " counts): no image content");
  }

  result_.window = window;
  if (!FindWire(frame, window, prediction)) {  // FindWire gave the reason
    tip_filter_.Miss();
    return result_;
  }
  result_.tip_mm = plane_.ToPlaneMm(result_.tip_px);

  // The gate, the border, the length, the confidence.
  if (prediction && !tip_filter_.Accepts(result_.tip_mm)) {
    return reject("tip " + Decimals((result_.tip_mm - *prediction).norm(), 2) +
                  " mm from its prediction, beyond the gate");
  }
  const double border = 2 * wire_radius_px_ + 1;
  if (result_.tip_px.x() < border || result_.tip_px.y() < border ||
      result_.tip_px.x() > frame.cols - border || result_.tip_px.y() > frame.rows - border) {
    return reject("wire reaches the edge of the image: the tip may be outside the view");
  }
  std::vector<Eigen::Vector2d> wire_mm;
  wire_mm.reserve(result_.wire_px.size());
  for (const auto& p : result_.wire_px) wire_mm.push_back(plane_.ToPlaneMm(p));
  if (PolylineLength(wire_mm) < config_.min_wire_length_mm()) {
    return reject("ridge at the insertion point shorter than min_wire_length_mm: no wire in view");
  }
  if (prediction) {
    result_.confidence *= 1.0 - 0.5 * (result_.tip_mm - *prediction).norm() / tip_filter_.gate_mm();
  }
  if (result_.confidence < config_.min_confidence()) {
    return reject("confidence " + Decimals(result_.confidence, 2) + " below min_confidence");
  }
  tip_filter_.Update(result_.tip_mm);
  result_.tip_valid = true;
  result_.points_mm = Resample(wire_mm, config_.point_spacing_mm(), config_.num_points());
  return result_;
}

bool WireTracker::FindWire(const cv::Mat& frame, const cv::Rect& window,
                           const std::optional<Eigen::Vector2d>& prediction) {
  const auto& ridge = config_.ridge();
  const Eigen::Vector2d offset(window.x, window.y);
  cv::Mat& attenuation = attenuation_.View(window.size(), CV_32F);
  cv::Mat& strength = strength_.View(window.size(), CV_32F);
  cv::Mat& low = low_.View(window.size(), CV_8UC1);
  cv::Mat& high = high_.View(window.size(), CV_8UC1);
  cv::Mat& labels = labels_.View(window.size(), CV_32S);
  cv::Mat& mask = mask_.View(window.size(), CV_8UC1);
  ToAttenuation(frame(window), &attenuation);
  ridge_.Apply(attenuation, &strength);

  // Hysteresis, then the component that passes the insertion point.
  cv::compare(strength, ridge.low_threshold(), low, cv::CMP_GT);
  cv::compare(strength, ridge.high_threshold(), high, cv::CMP_GT);
  // A wire seeds a thin line; noise or texture seeds everywhere, and some path through it
  // always reaches the insertion point: such a frame has no wire to report.
  const double seed_fraction = cv::countNonZero(high) / static_cast<double>(high.total());
  if (seed_fraction > ridge.max_seed_fraction()) {
    Fail("no distinct wire: " + Decimals(100 * seed_fraction, 1) +
         " % of the search window is ridge (max_seed_fraction " +
         Decimals(100 * ridge.max_seed_fraction(), 1) + " %): noise or texture");
    return false;
  }
  const int label_count =
      cv::connectedComponentsWithStats(low, labels, stats_, centroids_, 8, CV_32S);
  std::vector<uint8_t> seeded(static_cast<size_t>(label_count), 0), at_insertion(seeded);
  for (int v = 0; v < high.rows; ++v) {
    const uint8_t* h = high.ptr<uint8_t>(v);
    const int* l = labels.ptr<int>(v);
    for (int u = 0; u < high.cols; ++u)
      if (h[u]) seeded[static_cast<size_t>(l[u])] = 1;
  }
  const Eigen::Vector2d insertion = plane_.insertion_px() - offset;
  const double radius = config_.insertion_search_radius_px();
  for (int v = std::max(0, static_cast<int>(insertion.y() - radius));
       v < std::min(labels.rows, static_cast<int>(insertion.y() + radius) + 1); ++v) {
    const int* l = labels.ptr<int>(v);
    for (int u = std::max(0, static_cast<int>(insertion.x() - radius));
         u < std::min(labels.cols, static_cast<int>(insertion.x() + radius) + 1); ++u) {
      const double du = u + 0.5 - insertion.x(), dv = v + 0.5 - insertion.y();
      if (l[u] > 0 && du * du + dv * dv <= radius * radius)
        at_insertion[static_cast<size_t>(l[u])] = 1;
    }
  }
  // The wire's components and their bounding box.
  cv::Rect box;
  for (int k = 1; k < label_count; ++k) {
    at_insertion[static_cast<size_t>(k)] &= seeded[static_cast<size_t>(k)];
    if (!at_insertion[static_cast<size_t>(k)]) continue;
    const cv::Rect component(
        stats_.at<int>(k, cv::CC_STAT_LEFT), stats_.at<int>(k, cv::CC_STAT_TOP),
        stats_.at<int>(k, cv::CC_STAT_WIDTH), stats_.at<int>(k, cv::CC_STAT_HEIGHT));
    box = box.empty() ? component : (box | component);
  }
  if (box.empty()) {
    Fail("no ridge at the insertion point: no wire in view");
    return false;
  }
  for (int v = 0; v < labels.rows; ++v) {
    const int* l = labels.ptr<int>(v);
    uint8_t* m = mask.ptr<uint8_t>(v);
    for (int u = 0; u < labels.cols; ++u) m[u] = at_insertion[static_cast<size_t>(l[u])] ? 255 : 0;
  }
  // Thinning and the skeleton graph cost per pixel: only the wire's box (and a pixel of
  // background around it, so that its border does not touch the wire) is thinned and walked.
  const cv::Rect thin_box = cv::Rect(box.x - 1, box.y - 1, box.width + 2, box.height + 2) &
                            cv::Rect(cv::Point(0, 0), mask.size());
  cv::ximgproc::thinning(mask(thin_box), skeleton_, cv::ximgproc::THINNING_ZHANGSUEN);
  const Eigen::Vector2d box_origin(thin_box.x, thin_box.y);  // in the window

  const SkeletonGraph graph(skeleton_, insertion - box_origin, radius, 4 * wire_radius_px_);
  if (!graph.has_start()) {
    Fail("no wire skeleton near the insertion point");
    return false;
  }
  if (graph.ends().empty()) {
    Fail("the wire's skeleton has no end (a closed loop)");
    return false;
  }
  result_.wire_found = true;
  // The tip: the farthest end along the wire among those inside the gate (ends come farthest
  // first); without a track, or with none inside, the farthest end (the gate then rejects it).
  // Farthest rather than nearest the prediction: a short side branch left by thinning at a
  // bend may lie nearer a lagging prediction than the real tip does.
  const SkeletonEnd* tip_end = &graph.ends().front();
  if (prediction) {
    for (const SkeletonEnd& end : graph.ends()) {
      const Eigen::Vector2d px =
          Eigen::Vector2d(end.pixel.x + 0.5, end.pixel.y + 0.5) + box_origin + offset;
      if ((plane_.ToPlaneMm(px) - *prediction).norm() <= tip_filter_.gate_mm()) {
        tip_end = &end;
        break;
      }
    }
  }

  // Centreline samples every ~2 px, from the insertion to the tip.
  const std::vector<cv::Point> path = graph.PathTo(tip_end->pixel);
  std::vector<Eigen::Vector2d> samples;
  double since_last = 0;
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < path.size(); ++k) {
    const Eigen::Vector2d p =  // window coordinates
        Eigen::Vector2d(path[k].x + 0.5, path[k].y + 0.5) + box_origin;
    if (k > 0) since_last += (p - previous).norm();
    previous = p;
    if (k == 0 || k + 1 == path.size() || since_last >= 2.0) {
      samples.push_back(p);
      since_last = 0;
    }
  }
  const int n = static_cast<int>(samples.size());
  auto tangent_at = [&](int i) {
    const Eigen::Vector2d d = samples[static_cast<size_t>(std::min(n - 1, i + 2))] -
                              samples[static_cast<size_t>(std::max(0, i - 2))];
    return d.norm() > 0 ? Eigen::Vector2d(d / d.norm()) : Eigen::Vector2d(1, 0);
  };
  // Across the ridge: the vertex of a parabola through the strength at -1, 0, +1 px.
  std::vector<Eigen::Vector2d> refined(samples);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d t = tangent_at(i);
    const Eigen::Vector2d normal(-t.y(), t.x());
    const Eigen::Vector2d& p = samples[static_cast<size_t>(i)];
    const double fm = Sample(strength, p - normal), f0 = Sample(strength, p),
                 fp = Sample(strength, p + normal);
    const double curvature = fm - 2 * f0 + fp;
    if (curvature < 0)
      refined[static_cast<size_t>(i)] +=
          std::clamp(0.5 * (fm - fp) / curvature, -1.0, 1.0) * normal;
  }
  // Smoothing: a moving average over +-2 samples (+-4 px), symmetric windows shrinking at the
  // ends, so both end points stay where they are.
  std::vector<Eigen::Vector2d> smooth(refined);
  for (int i = 1; i + 1 < n; ++i) {
    const int half = std::min({2, i, n - 1 - i});
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = -half; k <= half; ++k) sum += refined[static_cast<size_t>(i + k)];
    smooth[static_cast<size_t>(i)] = sum / (2 * half + 1);
  }
  // The tip along the wire: the half-way point between the wire's level and the local
  // background just beyond the end is the edge of the rounded end; its centre lies a radius
  // back.
  Eigen::Vector2d tip = smooth.back();
  if (n >= 3) {
    Eigen::Vector2d t = smooth.back() - smooth[static_cast<size_t>(std::max(0, n - 4))];
    if (t.norm() > 0) {
      t.normalize();
      const double r = wire_radius_px_;
      // The profile is read from a lightly blurred attenuation image, blurred only in the patch
      // it reaches (8 px back, r + 9 ahead, a pixel more for interpolation): OpenCV takes the
      // pixels beyond a patch from the window around it, so the values are the window's.
      const int reach = static_cast<int>(std::ceil(std::max(8.0, r + 9))) + 2;
      const cv::Rect patch =
          cv::Rect(static_cast<int>(std::floor(tip.x())) - reach,
                   static_cast<int>(std::floor(tip.y())) - reach, 2 * reach + 1, 2 * reach + 1) &
          cv::Rect(0, 0, attenuation.cols, attenuation.rows);
      cv::GaussianBlur(attenuation(patch), smooth_, cv::Size(0, 0), 1.0);
      const Eigen::Vector2d patch_origin(patch.x, patch.y);
      auto profile = [&](double s) { return Sample(smooth_, tip + s * t - patch_origin); };
      std::vector<double> wire_level, background;
      for (double s = -8; s <= -3; s += 0.5) wire_level.push_back(profile(s));
      for (double s = r + 3; s <= r + 9; s += 0.5) background.push_back(profile(s));
      const double level = Median(wire_level), back = Median(background);
      if (level - back > 0.5 * ridge.low_threshold()) {
        const double half = 0.5 * (level + back);
        double previous = profile(-3);
        for (double s = -2.75; s <= r + 6; s += 0.25) {
          const double value = profile(s);
          if (previous >= half && value < half) {
            const double edge = s - 0.25 * (half - value) / (previous - value);
            tip += (edge - r) * t;
            break;
          }
          previous = value;
        }
      }
    }
  }
  smooth.back() = tip;

  // Confidence from the ridge strength over the last 2 mm.
  std::vector<double> near_tip;
  double walked = 0;
  for (int i = n - 1; i >= 0 && walked <= 2.0 * plane_.px_per_mm(); --i) {
    near_tip.push_back(Sample(strength, refined[static_cast<size_t>(i)]));
    if (i > 0)
      walked += (smooth[static_cast<size_t>(i)] - smooth[static_cast<size_t>(i - 1)]).norm();
  }
  result_.confidence = std::clamp(
      (Median(near_tip) - ridge.low_threshold()) / (ridge.high_threshold() - ridge.low_threshold()),
      0.0, 1.0);

  // Tip first, in image pixels, ending exactly at the insertion point.
  result_.wire_px.clear();
  for (int i = n - 1; i >= 0; --i)
    result_.wire_px.push_back(smooth[static_cast<size_t>(i)] + offset);
  result_.wire_px.push_back(plane_.insertion_px());
  result_.tip_px = result_.wire_px.front();
  return true;
}

}  // namespace gw::tracker
