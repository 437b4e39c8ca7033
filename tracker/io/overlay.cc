#include "tracker/io/overlay.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

namespace gw::tracker {
namespace {

constexpr int kShift = 4;  // sub-pixel drawing: 4 fractional bits

cv::Point DrawingPoint(const Eigen::Vector2d& px) {
  return cv::Point(static_cast<int>(std::lround((px.x() - 0.5) * (1 << kShift))),
                   static_cast<int>(std::lround((px.y() - 0.5) * (1 << kShift))));
}

}  // namespace

void DrawPolyline(const std::vector<Eigen::Vector2d>& points_px, const cv::Scalar& colour,
                  int thickness, cv::Mat* canvas) {
  for (size_t k = 1; k < points_px.size(); ++k) {
    cv::line(*canvas, DrawingPoint(points_px[k - 1]), DrawingPoint(points_px[k]), colour, thickness,
             cv::LINE_AA, kShift);
  }
}

cv::Mat ToColour(const cv::Mat& frame) {
  cv::Mat gray;
  if (frame.type() == CV_16UC1) {
    frame.convertTo(gray, CV_8U, 1.0 / 257.0);
  } else {
    gray = frame;
  }
  cv::Mat canvas;
  cv::cvtColor(gray, canvas, cv::COLOR_GRAY2BGR);
  return canvas;
}

cv::Mat DrawTracking(const cv::Mat& frame, const TrackResult& result, const ImagePlane& plane) {
  cv::Mat canvas = ToColour(frame);
  const cv::Scalar green(60, 220, 60), red(40, 40, 230), yellow(0, 220, 255), blue(230, 160, 40);
  if (result.window.area() > 0 && result.window.area() < frame.rows * frame.cols)
    cv::rectangle(canvas, result.window, blue, 1);
  DrawPolyline(result.wire_px, result.tip_valid ? green : red, 1, &canvas);
  for (const auto& p : result.points_mm) {
    cv::circle(canvas, DrawingPoint(plane.ToPixel(p)), 2 << kShift, yellow, 1, cv::LINE_AA, kShift);
  }
  cv::drawMarker(canvas, DrawingPoint(plane.insertion_px()) / (1 << kShift), blue,
                 cv::MARKER_TILTED_CROSS, 10, 1);
  if (result.wire_found) {
    cv::circle(canvas, DrawingPoint(result.tip_px), 5 << kShift, result.tip_valid ? green : red, 2,
               cv::LINE_AA, kShift);
  }
  const std::string label = "frame " + std::to_string(result.frame_index) +
                            (result.tip_valid ? "  tip valid, confidence " +
                                                    std::to_string(result.confidence).substr(0, 4)
                                              : "  " + result.reason);
  cv::putText(canvas, label, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              result.tip_valid ? green : red, 1, cv::LINE_AA);
  return canvas;
}

}  // namespace gw::tracker
