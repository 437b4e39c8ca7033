#include "sim_core/imaging/scene_picture.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace gw::sim {
namespace {

struct View {
  int horizontal_axis;  // 0 = x, 1 = y
  Vec3 lo, hi;
  double scale;
  int margin, offset_x;
  int height_px;
  cv::Point Map(const Vec3& p) const {
    const double u = (p[horizontal_axis] - lo[horizontal_axis]) * scale + margin + offset_x;
    const double v = height_px - margin - (p.z() - lo.z()) * scale;  // cranial up
    return cv::Point(static_cast<int>(std::lround(u * 16)), static_cast<int>(std::lround(v * 16)));
  }
};

void DrawView(const View& view, const VesselTree& vessel, const std::vector<Vec3>& wire,
              const std::vector<ScenePath>& paths, const std::vector<SceneMarker>& markers,
              cv::Mat* image) {
  // Lumen: a light fill with a darker outline, drawn as the union of its tubes.
  for (int pass = 0; pass < 2; ++pass) {
    for (const Segment& s : vessel.segments()) {
      const double r = 0.5 * (s.ra_mm + s.rb_mm);
      const int thickness = std::max(1, static_cast<int>(2 * r * view.scale) + (pass ? 0 : 3));
      const bool navigable = vessel.branches()[s.branch].navigable;
      const cv::Scalar colour =
          pass ? (navigable ? cv::Scalar(235, 225, 215) : cv::Scalar(215, 215, 225))
               : cv::Scalar(120, 110, 100);
      cv::line(*image, view.Map(s.a_mm), view.Map(s.b_mm), colour, thickness, cv::LINE_AA, 4);
    }
  }
  for (const ScenePath& path : paths) {
    for (size_t k = 0; k + 1 < path.points_mm.size(); ++k) {
      cv::line(*image, view.Map(path.points_mm[k]), view.Map(path.points_mm[k + 1]), path.bgr,
               path.thickness_px, cv::LINE_AA, 4);
    }
  }
  for (const SceneMarker& m : markers) {
    cv::circle(*image, view.Map(m.p_mm), 2 * 16, m.bgr, 1, cv::LINE_AA, 4);
  }
  for (size_t k = 0; k + 1 < wire.size(); ++k) {
    cv::line(*image, view.Map(wire[k]), view.Map(wire[k + 1]), cv::Scalar(30, 30, 200), 2,
             cv::LINE_AA, 4);
  }
  if (!wire.empty())
    cv::circle(*image, view.Map(wire[0]), 3 * 16, cv::Scalar(0, 0, 255), -1, cv::LINE_AA, 4);
  const Vec3& ins = vessel.insertion().point_mm;
  cv::drawMarker(*image, cv::Point(view.Map(ins).x / 16, view.Map(ins).y / 16),
                 cv::Scalar(0, 140, 0), cv::MARKER_TRIANGLE_UP, 12, 2);
}

}  // namespace

cv::Mat DrawScene(const VesselTree& vessel, const std::vector<Vec3>& wire_mm,
                  const std::vector<Vec3>& tip_path_mm, const std::string& title,
                  ScenePictureOptions options) {
  return DrawScene(vessel, wire_mm, {ScenePath{tip_path_mm}}, {}, title, options);
}

cv::Mat DrawScene(const VesselTree& vessel, const std::vector<Vec3>& wire_mm,
                  const std::vector<ScenePath>& paths, const std::vector<SceneMarker>& markers,
                  const std::string& title, ScenePictureOptions options) {
  Vec3 lo, hi;
  vessel.Bounds(&lo, &hi);
  const double s = options.pixels_per_mm;
  const int m = options.margin_px;
  const int width_front = static_cast<int>((hi.x() - lo.x()) * s) + 2 * m;
  const int width_side = static_cast<int>((hi.y() - lo.y()) * s) + 2 * m;
  const int height = static_cast<int>((hi.z() - lo.z()) * s) + 2 * m + 24;
  cv::Mat image(height, width_front + width_side, CV_8UC3, cv::Scalar(255, 255, 255));
  const View front{0, lo, hi, s, m, 0, height};
  const View side{1, lo, hi, s, m, width_front, height};
  DrawView(front, vessel, wire_mm, paths, markers, &image);
  DrawView(side, vessel, wire_mm, paths, markers, &image);
  cv::line(image, cv::Point(width_front, 0), cv::Point(width_front, height),
           cv::Scalar(180, 180, 180), 1);
  cv::putText(image, title, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(40, 40, 40),
              1, cv::LINE_AA);
  cv::putText(image, "frontal (x-z)", cv::Point(8, height - 6), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  cv::putText(image, "lateral (y-z)", cv::Point(width_front + 8, height - 6),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  return image;
}

}  // namespace gw::sim
