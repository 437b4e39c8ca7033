#include "tracker/io/frame_source.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace gw::tracker {
namespace {

cv::Mat ToSingleChannel(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

bool IsImageFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" || ext == ".jpeg" ||
         ext == ".bmp" || ext == ".pgm";
}

class ImageFolderSource : public FrameSource {
 public:
  ImageFolderSource(std::string path, double frame_rate_hz)
      : path_(std::move(path)), frame_rate_hz_(frame_rate_hz) {
    std::error_code error;
    if (!std::filesystem::is_directory(path_, error))
      throw FrameSourceError(path_ + ": not a folder");
    for (const auto& entry : std::filesystem::directory_iterator(path_)) {
      if (!entry.is_regular_file()) continue;
      if (!IsImageFile(entry.path())) {
        throw FrameSourceError(entry.path().string() +
                               ": not an image file (a frame folder holds PNG, TIFF, JPEG, BMP "
                               "or PGM frames only)");
      }
      files_.push_back(entry.path());
    }
    if (files_.empty()) throw FrameSourceError(path_ + ": no image files in the folder");
    std::sort(files_.begin(), files_.end());
  }

  std::optional<SourceFrame> Next() override {
    if (next_ >= files_.size()) return std::nullopt;
    const auto& file = files_[next_];
    cv::Mat image = cv::imread(file.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
    if (image.empty()) throw FrameSourceError(file.string() + ": cannot be decoded as an image");
    if (image.depth() != CV_8U && image.depth() != CV_16U) {
      throw FrameSourceError(file.string() + ": pixel depth other than 8 or 16 bits");
    }
    SourceFrame frame{next_, static_cast<double>(next_) / frame_rate_hz_, file.filename().string(),
                      ToSingleChannel(image), ""};
    ++next_;
    return frame;
  }
  std::string Describe() const override {
    return path_ + " (" + std::to_string(files_.size()) + " images)";
  }

 private:
  std::string path_;
  double frame_rate_hz_;
  std::vector<std::filesystem::path> files_;
  uint64_t next_ = 0;
};

class CaptureSource : public FrameSource {
 public:
  // expected_frames: what the file's header announces (0: unknown, or a camera).
  CaptureSource(cv::VideoCapture capture, std::string what, double frame_rate_hz,
                int64_t expected_frames)
      : capture_(std::move(capture)),
        what_(std::move(what)),
        frame_rate_hz_(frame_rate_hz),
        expected_frames_(expected_frames) {}

  std::optional<SourceFrame> Next() override {
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) {
      if (expected_frames_ > 0 && static_cast<int64_t>(next_) < expected_frames_) {
        throw FrameSourceError(what_ + ": the video ends after " + std::to_string(next_) +
                               " of the " + std::to_string(expected_frames_) +
                               " frames its header announces (truncated or damaged)");
      }
      return std::nullopt;
    }
    if (image.depth() != CV_8U && image.depth() != CV_16U)
      throw FrameSourceError(what_ + ": frame " + std::to_string(next_) +
                             " is neither 8 nor 16 bit");
    // Files play at their configured rate; a camera's frames are stamped as they arrive.
    const auto now = std::chrono::steady_clock::now();
    if (next_ == 0) first_ = now;
    const double stamp_s = frame_rate_hz_ > 0 ? static_cast<double>(next_) / frame_rate_hz_
                                              : std::chrono::duration<double>(now - first_).count();
    SourceFrame frame{next_, stamp_s, "", ToSingleChannel(image), ""};
    ++next_;
    return frame;
  }
  std::string Describe() const override { return what_; }

 private:
  cv::VideoCapture capture_;
  std::string what_;
  double frame_rate_hz_;
  int64_t expected_frames_;
  uint64_t next_ = 0;
  std::chrono::steady_clock::time_point first_;
};

}  // namespace

std::unique_ptr<FrameSource> OpenImageFolder(const std::string& path, double frame_rate_hz) {
  return std::make_unique<ImageFolderSource>(path, frame_rate_hz);
}

std::unique_ptr<FrameSource> OpenVideoFile(const std::string& path, double frame_rate_hz) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw FrameSourceError(path + ": no such video file");
  cv::VideoCapture capture(path);
  if (!capture.isOpened()) throw FrameSourceError(path + ": cannot be opened as a video");
  const auto expected = static_cast<int64_t>(capture.get(cv::CAP_PROP_FRAME_COUNT));
  return std::make_unique<CaptureSource>(std::move(capture), path, frame_rate_hz, expected);
}

std::unique_ptr<FrameSource> OpenCamera(int index) {
  cv::VideoCapture capture(index);
  if (!capture.isOpened())
    throw FrameSourceError("camera " + std::to_string(index) + ": cannot be opened");
  return std::make_unique<CaptureSource>(std::move(capture), "camera " + std::to_string(index), 0.0,
                                         0);
}

std::unique_ptr<FrameSource> OpenFramesPath(const std::string& path, double frame_rate_hz) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) return OpenImageFolder(path, frame_rate_hz);
  return OpenVideoFile(path, frame_rate_hz);
}

}  // namespace gw::tracker
