#include "manipulator_agent/manipulator_agent_config.h"

namespace gw::manipulator {

void CheckManipulatorAgentConfig(const gw::config::ManipulatorAgentConfig& config,
                                 gw::config::ConfigChecker& checker) {
  const auto& limits = config.limits();
  checker.Expect(limits.max_travel_mm() > limits.min_travel_mm(), "limits.max_travel_mm",
                 "must exceed limits.min_travel_mm (" + std::to_string(limits.min_travel_mm()) +
                     ")");
  checker.Expect(config.backend() != gw::config::ManipulatorAgentConfig::SERIAL ||
                     !config.serial_device().empty(),
                 "serial_device", "must name the device (e.g. /dev/ttyUSB0) for backend SERIAL");
  checker.Expect(config.state_period_s() <= config.watchdog_timeout_s(), "state_period_s",
                 "must not exceed watchdog_timeout_s, or a stop would be reported late");
  checker.Expect(config.control_period_s() * 3 <= config.device_watchdog_s(), "control_period_s",
                 "must be at most a third of device_watchdog_s, or the device stops by itself "
                 "between two ticks");
  checker.Expect(config.link_timeout_s() >= 2 * config.control_period_s(), "link_timeout_s",
                 "must be at least two control periods");
}

}  // namespace gw::manipulator
