// Synthetic fluoroscopy as the imaging would publish it: simulated episodes on the default
// vessel and C-arm, rendered (tracker/synthetic/), wrapped as FluoroFrame samples. For the
// tracker process's tests and its latency benchmark.
#pragma once

#include <cstring>
#include <opencv2/core.hpp>
#include <vector>

#include "gw_tb.h"

namespace gw::tracker::testing {

inline gw::tb::v2::FluoroFrame ToFluoroFrame(const cv::Mat& image, uint64_t frame_seq,
                                             double stamp_s, float pixel_pitch_mm) {
  gw::tb::v2::FluoroFrame frame;
  frame.frame_seq(frame_seq);
  frame.stamp_s(stamp_s);
  frame.width(static_cast<uint16_t>(image.cols));
  frame.height(static_cast<uint16_t>(image.rows));
  frame.format(image.depth() == CV_16U ? gw::tb::v2::PIXEL_MONO16 : gw::tb::v2::PIXEL_MONO8);
  frame.pixel_pitch_mm(pixel_pitch_mm);
  std::vector<uint8_t> pixels(image.total() * image.elemSize());
  const cv::Mat continuous = image.isContinuous() ? image : image.clone();
  if (!pixels.empty()) std::memcpy(pixels.data(), continuous.data, pixels.size());  // 0x0 too
  frame.pixels(std::move(pixels));
  return frame;
}

}  // namespace gw::tracker::testing
