#include "tracker/tracker_config.h"

namespace gw::tracker {

void CheckTrackerConfig(const gw::config::TrackerConfig& config,
                        gw::config::ConfigChecker& checker) {
  using Source = gw::config::FrameSourceConfig;
  const auto kind = config.source().kind();
  checker.Expect(!(kind == Source::VIDEO_FILE || kind == Source::IMAGE_FOLDER) ||
                     !config.source().path().empty(),
                 "source.path", "must name the file or folder for source.kind " +
                                    Source::Kind_Name(kind));
  checker.Expect(config.tip_filter().gate_mm() > config.tip_filter().measurement_noise_mm(),
                 "tip_filter.gate_mm",
                 "must exceed tip_filter.measurement_noise_mm, or every measurement is gated out");
}

}  // namespace gw::tracker
