// Where frames come from, behind one interface: a video file, a folder of images, or a camera
// (OpenCV's VideoCapture and imread). The DDS topic source lives with the process
// (tracker/node/), which is the only part that knows DDS.
//
// Frames come out as one channel (colour is converted to grey), 8 or 16 bits as stored, with a
// running index and a time stamp. A file that cannot be read is a FrameSourceError naming it,
// and so is a video that ends before the frame count its header announces (truncated), after
// its readable frames were delivered.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "idl/config/tracker.pb.h"

namespace gw::tracker {

class FrameSourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SourceFrame {
  uint64_t index = 0;  // 0, 1, 2, ... in the order read; the topic's frame_seq
  double stamp_s = 0;  // acquisition: seconds since the epoch (topic), or from the first
                       // frame (files: index / frame rate; a camera: as frames arrive)
  std::string name;    // the file name for a folder, else empty
  cv::Mat image;       // CV_8UC1 or CV_16UC1; empty when `problem` says why
  // A frame that arrived but cannot be used (a live source does not end on a bad frame): what
  // was wrong with it. Empty for a good frame.
  std::string problem;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame, or empty at the end. Throws FrameSourceError on an unreadable frame.
  virtual std::optional<SourceFrame> Next() = 0;
  virtual std::string Describe() const = 0;
};

// A folder of image files (PNG, TIFF, JPEG, BMP, PGM), read in name order. A folder without
// images, or a file with an image extension that does not decode, is an error naming it; other
// files are an error too (a folder of frames holds frames only).
std::unique_ptr<FrameSource> OpenImageFolder(const std::string& path, double frame_rate_hz);
std::unique_ptr<FrameSource> OpenVideoFile(const std::string& path, double frame_rate_hz);
std::unique_ptr<FrameSource> OpenCamera(int index);
// A folder or a video file, by what `path` is.
std::unique_ptr<FrameSource> OpenFramesPath(const std::string& path, double frame_rate_hz);

}  // namespace gw::tracker
