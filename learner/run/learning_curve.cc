#include "learner/run/learning_curve.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace gw::learner {
namespace {

cv::Scalar Bgr(int rgb) { return cv::Scalar(rgb & 0xff, (rgb >> 8) & 0xff, (rgb >> 16) & 0xff); }

std::string Tick(double v) {
  char buf[32];
  if (std::abs(v) >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.1fM", v / 1e6);
  } else if (std::abs(v) >= 1e3) {
    std::snprintf(buf, sizeof buf, "%.0fk", v / 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", v);  // 120 min, not 1.2e+02
  }
  return buf;
}

}  // namespace

void DrawLearningCurve(const std::vector<CurveSeries>& series, const PlotAxes& axes,
                       const std::filesystem::path& png_path) {
  const int width = 900, height = 520, left = 95, right = 30, top = 50, bottom = 70;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double x_max = 1;
  for (const CurveSeries& s : series) {
    for (double x : s.x) x_max = std::max(x_max, x);
  }
  const double y_span = std::max(axes.y_max - axes.y_min, 1e-9);
  const auto px = [&](double x, double y) {
    return cv::Point(
        left + static_cast<int>((width - left - right) * x / x_max),
        height - bottom - static_cast<int>((height - top - bottom) * (y - axes.y_min) / y_span));
  };
  const cv::Scalar grey(200, 200, 200), black(0, 0, 0);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (int i = 0; i <= 5; ++i) {
    const double y = axes.y_min + y_span * i / 5;
    cv::line(img, px(0, y), px(x_max, y), grey, 1);
    cv::putText(img, Tick(y), px(0, y) + cv::Point(-60, 5), font, 0.45, black, 1, cv::LINE_AA);
    const double x = x_max * i / 5;
    cv::line(img, px(x, axes.y_min), px(x, axes.y_max), grey, 1);
    cv::putText(img, Tick(x), px(x, axes.y_min) + cv::Point(-15, 20), font, 0.45, black, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, px(0, axes.y_max), px(x_max, axes.y_min), black, 1);
  if (axes.y_reference >= axes.y_min) {
    for (int x = left; x < width - right; x += 12) {
      const int y = px(0, axes.y_reference).y;
      cv::line(img, {x, y}, {std::min(x + 6, width - right), y}, cv::Scalar(80, 80, 80), 1);
    }
  }
  int legend_y = top + 18;
  for (const CurveSeries& s : series) {
    const cv::Scalar colour = Bgr(s.rgb);
    for (size_t i = 1; i < s.x.size(); ++i) {
      cv::line(img, px(s.x[i - 1], s.y[i - 1]), px(s.x[i], s.y[i]), colour, 2, cv::LINE_AA);
    }
    for (size_t i = 0; i < s.x.size(); ++i) cv::circle(img, px(s.x[i], s.y[i]), 3, colour, -1);
    cv::line(img, {left + 12, legend_y - 4}, {left + 40, legend_y - 4}, colour, 2);
    cv::putText(img, s.label, {left + 46, legend_y}, font, 0.5, black, 1, cv::LINE_AA);
    legend_y += 20;
  }
  cv::putText(img, axes.title, {left, 30}, font, 0.65, black, 1, cv::LINE_AA);
  cv::putText(img, axes.x_label, {width / 2 - 60, height - 20}, font, 0.5, black, 1, cv::LINE_AA);
  cv::Mat label(30, height, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label, axes.y_label, {height / 2 - 60, 20}, font, 0.5, black, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  rotated.copyTo(img(cv::Rect(0, 0, 30, height)));
  std::filesystem::path tmp = png_path;
  tmp += ".tmp.png";
  if (!cv::imwrite(tmp.string(), img)) {
    throw std::runtime_error("cannot write the learning curve " + png_path.string());
  }
  std::filesystem::rename(tmp, png_path);
}

}  // namespace gw::learner
