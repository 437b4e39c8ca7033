#include "actor_worker/testbench/bench_episode_video.h"

#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace gw::actor {

namespace {

constexpr size_t kMaxQueuedFrames = 64;  // about 8 s at 7.5 Hz: the encoder is far behind
const cv::Scalar kTarget(0, 200, 255), kTip(0, 255, 0), kTrail(255, 200, 0), kText(255, 255, 255);

}  // namespace

EpisodeVideo::EpisodeVideo(BenchIo* io, const gw::sim::CArm& carm,
                           const gw::sim::VesselTree& vessel, double fps, double success_radius_mm)
    : io_(io), carm_(carm), fps_(fps), success_radius_mm_(success_radius_mm) {
  origin_iso_mm_ = carm_.ToIsocenterMm(vessel.insertion().point_mm);
  thread_ = std::thread([this] { Loop(); });
}

EpisodeVideo::~EpisodeVideo() { Finish(); }

void EpisodeVideo::Finish() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

Eigen::Vector2d EpisodeVideo::ImageMmToPixel(const Eigen::Vector2d& image_mm) const {
  // The inverse of the observation's image plane: isocentre mm -> detector mm -> pixels.
  const auto& g = carm_.geometry();
  const Eigen::Vector2d detector_mm = (image_mm + origin_iso_mm_) * carm_.magnification();
  return {0.5 * g.width_px + detector_mm.x() / g.pixel_pitch_mm,
          0.5 * g.height_px - detector_mm.y() / g.pixel_pitch_mm};
}

void EpisodeVideo::Push(Job job, bool may_drop) {
  {
    std::lock_guard lock(mutex_);
    if (stop_) return;  // finished: nothing more is recorded
    if (may_drop && jobs_.size() >= kMaxQueuedFrames) {
      ++missing_;
      return;
    }
    jobs_.push_back(std::move(job));
  }
  wake_.notify_all();
}

void EpisodeVideo::Begin(const std::filesystem::path& path, const Eigen::Vector3d& target_mm,
                         const std::string& title) {
  Job job;
  job.kind = Job::kBegin;
  job.path = path;
  job.target_mm = target_mm;
  job.text = title;
  Push(std::move(job), false);
}

void EpisodeVideo::Add(const BenchStepRecord& record) {
  Job job;
  job.kind = Job::kFrame;
  job.record = record;
  Push(std::move(job), true);
}

void EpisodeVideo::End(const std::string& verdict, bool success, bool keep) {
  Job job;
  job.kind = Job::kEnd;
  job.text = verdict;
  job.success = success;
  job.keep = keep;
  Push(std::move(job), false);
}

int EpisodeVideo::frames_written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

int EpisodeVideo::frames_missing() const {
  std::lock_guard lock(mutex_);
  return missing_;
}

void EpisodeVideo::Loop() {
  cv::VideoWriter writer;
  std::filesystem::path path;
  std::string title;
  Eigen::Vector3d target_mm = Eigen::Vector3d::Zero();
  std::vector<cv::Point> trail;
  cv::Mat image, colour, last;
  auto put = [](cv::Mat* canvas, const std::string& text, int row, const cv::Scalar& c) {
    cv::putText(*canvas, text, cv::Point(12, 28 + 26 * row), cv::FONT_HERSHEY_SIMPLEX, 0.7,
                cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
    cv::putText(*canvas, text, cv::Point(12, 28 + 26 * row), cv::FONT_HERSHEY_SIMPLEX, 0.7, c, 1,
                cv::LINE_AA);
  };
  while (true) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) break;  // stopped, everything written
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    if (job.kind == Job::kBegin) {
      writer.release();
      path = job.path;
      title = job.text;
      target_mm = job.target_mm;
      trail.clear();
      last.release();
      continue;
    }
    if (job.kind == Job::kEnd) {
      if (writer.isOpened() && !last.empty()) {
        cv::Mat verdict = last.clone();
        put(&verdict, job.text, 3, job.success ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255));
        for (int k = 0; k < std::max(1, static_cast<int>(fps_)); ++k) writer.write(verdict);
      }
      writer.release();
      if (!job.keep) {
        std::error_code ignored;
        std::filesystem::remove(path, ignored);
      }
      continue;
    }
    const BenchStepRecord& r = job.record;
    if (!io_->CopyImage(r.frame_seq, &image) || image.empty()) {
      std::lock_guard lock(mutex_);
      ++missing_;
      continue;
    }
    if (image.channels() == 1) {
      cv::Mat eight;
      if (image.depth() == CV_16U) {
        image.convertTo(eight, CV_8U, 1.0 / 256);
      } else {
        eight = image;
      }
      cv::cvtColor(eight, colour, cv::COLOR_GRAY2BGR);
    } else {
      colour = image.clone();
    }
    if (!writer.isOpened()) {
      writer.open(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, colour.size());
      if (!writer.isOpened()) {
        std::lock_guard lock(mutex_);
        ++missing_;
        continue;
      }
    }
    const Eigen::Vector2d target_px = carm_.ToPixel(target_mm);
    const double radius_px =
        success_radius_mm_ * carm_.MagnificationAt(target_mm) / carm_.geometry().pixel_pitch_mm;
    cv::circle(colour, cv::Point(static_cast<int>(target_px.x()), static_cast<int>(target_px.y())),
               static_cast<int>(radius_px), kTarget, 2, cv::LINE_AA);
    cv::drawMarker(colour,
                   cv::Point(static_cast<int>(target_px.x()), static_cast<int>(target_px.y())),
                   kTarget, cv::MARKER_CROSS, 14, 2);
    const Eigen::Vector2d tip_px = ImageMmToPixel(r.tip_image_mm);
    const cv::Point tip(static_cast<int>(tip_px.x()), static_cast<int>(tip_px.y()));
    trail.push_back(tip);
    if (trail.size() > 1) cv::polylines(colour, trail, false, kTrail, 1, cv::LINE_AA);
    cv::circle(colour, tip, 6, kTip, 2, cv::LINE_AA);
    char line[160];
    put(&colour, title, 0, kText);
    std::snprintf(line, sizeof line, "step %d  frame %llu  tip in %s", r.step,
                  static_cast<unsigned long long>(r.frame_seq),
                  r.tip_branch.empty() ? "-" : r.tip_branch.c_str());
    put(&colour, line, 1, kText);
    std::snprintf(line, sizeof line, "command %+.2f rad/s  %+.1f mm/s  inserted %.0f mm",
                  r.rotation_rad_s, r.translation_mm_s, r.inserted_mm);
    put(&colour, line, 2, kText);
    writer.write(colour);
    last = colour;
    std::lock_guard lock(mutex_);
    ++written_;
  }
  writer.release();
}

}  // namespace gw::actor
