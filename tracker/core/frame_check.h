// The frames the tracker accepts, and the first line of defence against bad ones.
//
// A frame is one channel of 8 or 16 bits (CV_8UC1, CV_16UC1), within the configured size
// limits. Raw payloads from the wire (FluoroFrame) are checked before they are wrapped: the byte
// count must be exactly width x height x bytes per pixel, the pixel format one the tracker knows.
// Every violation is a FrameError whose message says what was wrong; nothing is guessed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "idl/config/tracker.pb.h"

namespace gw::tracker {

class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The pixel formats of a raw payload (the values of gw_tb.idl's PixelFormat).
inline constexpr int kPixelMono8 = 0;
inline constexpr int kPixelMono16 = 1;  // little endian

// Throws FrameError unless `frame` is a non-empty CV_8UC1 or CV_16UC1 image within `limits`.
void CheckFrame(const cv::Mat& frame, const gw::config::FrameLimitsConfig& limits);

// A checked copy of a raw payload as a CV_8UC1 or CV_16UC1 image.
cv::Mat DecodeRawFrame(int width, int height, int pixel_format, const uint8_t* bytes,
                       size_t byte_count, const gw::config::FrameLimitsConfig& limits);

}  // namespace gw::tracker
