#include "tracker/core/tracker_config.h"

#include <cmath>
#include <string>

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
  checker.Expect(config.ridge().low_threshold() < config.ridge().high_threshold(),
                 "ridge.low_threshold",
                 "must be below ridge.high_threshold (hysteresis extends what the high one seeds)");
  checker.Expect(
      config.orientation().rotate_deg() % 90 == 0, "orientation.rotate_deg",
      "must be 0, 90, 180 or 270, got " + std::to_string(config.orientation().rotate_deg()));
  checker.Expect(config.limits().min_width_px() <= config.limits().max_width_px(),
                 "limits.min_width_px", "must not exceed limits.max_width_px");
  checker.Expect(config.limits().min_height_px() <= config.limits().max_height_px(),
                 "limits.min_height_px", "must not exceed limits.max_height_px");
  if (!config.vessel().empty()) {
    // The back-projection uses the C-arm of `imaging`; the 2-D coordinates use pixel_pitch_mm
    // and magnification. Two descriptions of one C-arm must agree.
    const auto& imaging = config.imaging();
    checker.Expect(std::abs(imaging.pixel_pitch_mm() - config.pixel_pitch_mm()) < 1e-9,
                   "imaging.pixel_pitch_mm", "must equal pixel_pitch_mm when a vessel is set");
    const double magnification =
        imaging.source_to_isocenter_mm() > 0
            ? imaging.source_to_image_mm() / imaging.source_to_isocenter_mm()
            : 0;
    checker.Expect(std::abs(magnification - config.magnification()) < 1e-6,
                   "imaging.source_to_isocenter_mm",
                   "source_to_image_mm / source_to_isocenter_mm must equal magnification (" +
                       std::to_string(config.magnification()) + ") when a vessel is set");
  }
}

}  // namespace gw::tracker
