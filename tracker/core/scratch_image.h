// A reusable image buffer for per-frame scratch whose size changes from frame to frame (the
// search window follows the wire): every view, up to the largest size asked for, shares one
// allocation. Reallocating a few hundred kilobytes per frame cost the tracker page faults and
// zeroing worth a fifth of its time (perf, tracker_bench).
//
// The view is a header into the buffer; OpenCV functions given it as their output of the same
// size and type write into it (Mat::create keeps a header of the right size and type).
#pragma once

#include <algorithm>
#include <opencv2/core.hpp>

namespace gw::tracker {

class ScratchImage {
 public:
  // A `size` view of the buffer, of `type`; the buffer grows (and only grows) to hold it.
  cv::Mat& View(cv::Size size, int type) {
    if (buffer_.type() != type || buffer_.cols < size.width || buffer_.rows < size.height) {
      buffer_.create(std::max(size.height, buffer_.rows), std::max(size.width, buffer_.cols), type);
    }
    view_ = buffer_(cv::Rect(0, 0, size.width, size.height));
    return view_;
  }

 private:
  cv::Mat buffer_, view_;
};

}  // namespace gw::tracker
