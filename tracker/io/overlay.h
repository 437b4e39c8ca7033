// Pictures of what the tracker saw: the frame with the tracked wire, its points and the tip
// (green when valid, red with the reason when not), and the registered vessel tree over a frame.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "tracker/core/image_plane.h"
#include "tracker/core/wire_tracker.h"

namespace gw::tracker {

// A colour (CV_8UC3) copy of `frame` (8 or 16 bit), to draw on.
cv::Mat ToColour(const cv::Mat& frame);

// A colour copy of `frame` with `result` drawn on it.
cv::Mat DrawTracking(const cv::Mat& frame, const TrackResult& result, const ImagePlane& plane);

// Polylines in pixel coordinates (centre of the top-left pixel at (0.5, 0.5)) drawn on `canvas`
// (CV_8UC3), anti-aliased.
void DrawPolyline(const std::vector<Eigen::Vector2d>& points_px, const cv::Scalar& colour,
                  int thickness, cv::Mat* canvas);

}  // namespace gw::tracker
