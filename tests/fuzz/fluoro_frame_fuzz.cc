// Fuzz target: the tracker's decoding of FluoroFrame samples from serialised bytes: the CDR a
// reader gets, then DecodeRawFrame with the default tracker's frame limits. A bad frame must end
// in FrameError naming what was wrong; what it accepts is an image of the frame's size.
#include <cstddef>
#include <cstdint>

#include "deploy/runtime/process_config.h"
#include "gw_tbPubSubTypes.h"
#include "idl/config/config_loader.h"
#include "idl/config/tracker.pb.h"
#include "tests/fuzz/wire_sample.h"
#include "tracker/core/frame_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gw::config::TrackerConfig defaults = [] {
    gw::config::TrackerConfig config;
    gw::config::LoadConfigFile(gw::deploy::DefaultConfigPath("tracker"), &config);
    return config;
  }();
  gw::tb::v2::FluoroFrame frame;
  if (!gw::fuzz::Deserialize<gw::tb::v2::FluoroFramePubSubType>(
          std::string_view(reinterpret_cast<const char*>(data), size), &frame)) {
    return 0;
  }
  try {
    const cv::Mat image = gw::tracker::DecodeRawFrame(
        frame.width(), frame.height(), static_cast<int>(frame.format()), frame.pixels().data(),
        frame.pixels().size(), defaults.limits());
    if (image.cols != frame.width() || image.rows != frame.height()) __builtin_trap();
  } catch (const gw::tracker::FrameError&) {
  }
  return 0;
}
