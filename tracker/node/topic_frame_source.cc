#include "tracker/node/topic_frame_source.h"

#include <chrono>
#include <cmath>
#include <string>

#include "tracker/core/frame_check.h"

namespace gw::tracker {

namespace {

class TopicFrameSource : public FrameSource {
 public:
  TopicFrameSource(gw::dds::Participant& participant, const gw::config::TrackerConfig& config,
                   std::function<bool()> stop_requested)
      : reader_(participant.MakeReader<gw::tb::v2::FluoroFrame>()),
        limits_(config.limits()),
        pixel_pitch_mm_(config.pixel_pitch_mm()),
        domain_(participant.domain_id()),
        stop_requested_(std::move(stop_requested)) {}

  std::optional<SourceFrame> Next() override {
    while (!stop_requested_()) {
      if (auto sample = reader_.TakeNext()) return Decode(*sample);
      reader_.WaitForData(std::chrono::milliseconds(100));
    }
    return std::nullopt;
  }

  std::string Describe() const override {
    return "topic gw/tb/FluoroFrame on domain " + std::to_string(domain_);
  }

 private:
  SourceFrame Decode(const gw::tb::v2::FluoroFrame& sample) const {
    SourceFrame frame;
    frame.index = sample.frame_seq();
    frame.stamp_s = sample.stamp_s();
    // 0 means the imaging did not say; anything else must be the pitch the points are
    // registered with, or every millimetre the tracker reports would be wrong.
    const double pitch = sample.pixel_pitch_mm();
    if (pitch != 0 && std::abs(pitch - pixel_pitch_mm_) > 1e-4 * pixel_pitch_mm_) {
      frame.problem = "pixel_pitch_mm " + std::to_string(pitch) +
                      " differs from the registration's " + std::to_string(pixel_pitch_mm_);
      return frame;
    }
    try {
      frame.image =
          DecodeRawFrame(sample.width(), sample.height(), static_cast<int>(sample.format()),
                         sample.pixels().data(), sample.pixels().size(), limits_);
    } catch (const FrameError& e) {
      frame.problem = e.what();
    }
    return frame;
  }

  gw::dds::Reader<gw::tb::v2::FluoroFrame> reader_;
  gw::config::FrameLimitsConfig limits_;
  double pixel_pitch_mm_;
  uint32_t domain_;
  std::function<bool()> stop_requested_;
};

}  // namespace

std::unique_ptr<FrameSource> OpenFrameTopic(gw::dds::Participant& participant,
                                            const gw::config::TrackerConfig& config,
                                            std::function<bool()> stop_requested) {
  return std::make_unique<TopicFrameSource>(participant, config, std::move(stop_requested));
}

}  // namespace gw::tracker
