#include "tracker/core/frame_check.h"

#include <cstring>
#include <string>

namespace gw::tracker {
namespace {

std::string Size(int width, int height) {
  return std::to_string(width) + " x " + std::to_string(height);
}

void CheckSize(int width, int height, const gw::config::FrameLimitsConfig& limits) {
  if (width <= 0 || height <= 0) throw FrameError("empty frame (" + Size(width, height) + ")");
  if (width > limits.max_width_px() || height > limits.max_height_px()) {
    throw FrameError("frame of " + Size(width, height) + " px exceeds the limit of " +
                     Size(limits.max_width_px(), limits.max_height_px()));
  }
  if (width < limits.min_width_px() || height < limits.min_height_px()) {
    throw FrameError("frame of " + Size(width, height) + " px is below the minimum of " +
                     Size(limits.min_width_px(), limits.min_height_px()));
  }
}

}  // namespace

void CheckFrame(const cv::Mat& frame, const gw::config::FrameLimitsConfig& limits) {
  if (frame.empty()) throw FrameError("empty frame");
  if (frame.type() != CV_8UC1 && frame.type() != CV_16UC1) {
    throw FrameError("unsupported pixel type (OpenCV type " + std::to_string(frame.type()) +
                     "): the tracker takes one channel of 8 or 16 bits");
  }
  CheckSize(frame.cols, frame.rows, limits);
}

cv::Mat DecodeRawFrame(int width, int height, int pixel_format, const uint8_t* bytes,
                       size_t byte_count, const gw::config::FrameLimitsConfig& limits) {
  int bytes_per_pixel = 0;
  if (pixel_format == kPixelMono8) {
    bytes_per_pixel = 1;
  } else if (pixel_format == kPixelMono16) {
    bytes_per_pixel = 2;
  } else {
    throw FrameError("unknown pixel format " + std::to_string(pixel_format) +
                     " (known: 0 = MONO8, 1 = MONO16)");
  }
  CheckSize(width, height, limits);
  const size_t expected = static_cast<size_t>(width) * static_cast<size_t>(height) *
                          static_cast<size_t>(bytes_per_pixel);
  if (byte_count != expected) {
    throw FrameError("payload of " + std::to_string(byte_count) + " bytes for a " +
                     Size(width, height) + " frame of " + std::to_string(bytes_per_pixel) +
                     " byte(s) per pixel, which needs " + std::to_string(expected));
  }
  cv::Mat frame(height, width, bytes_per_pixel == 1 ? CV_8UC1 : CV_16UC1);
  if (bytes_per_pixel == 1) {
    std::memcpy(frame.data, bytes, expected);
  } else {
    // Little endian on the wire whatever the host's order.
    for (int v = 0; v < height; ++v) {
      uint16_t* row = frame.ptr<uint16_t>(v);
      const uint8_t* in = bytes + static_cast<size_t>(v) * static_cast<size_t>(width) * 2;
      for (int u = 0; u < width; ++u)
        row[u] = static_cast<uint16_t>(in[2 * u] | (in[2 * u + 1] << 8));
    }
  }
  return frame;
}

}  // namespace gw::tracker
