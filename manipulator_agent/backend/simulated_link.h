// The simulated backend's link: the device firmware (device/device_firmware.h) with a ramp
// motion model, in the same process, behind the ByteLink interface, so the simulated backend
// speaks the same protocol through the same client as a real device does. Time is the steady
// clock; the firmware is ticked whenever the link is used.
#pragma once

#include <chrono>
#include <memory>

#include "manipulator_agent/backend/byte_link.h"
#include "manipulator_agent/device/device_firmware.h"

namespace gw::manipulator {

class SimulatedLink : public ByteLink {
 public:
  SimulatedLink(const RampMotionSettings& motion, const FirmwareSettings& firmware);

  void Write(const uint8_t* data, size_t size) override;
  size_t Read(uint8_t* data, size_t capacity, int timeout_ms) override;
  std::string Describe() const override { return "simulated device (in-process firmware)"; }

  // For tests: the device behind the link.
  DeviceFirmware& firmware() { return firmware_; }

 private:
  int64_t NowMs() const;
  void TickTo(int64_t now_ms);

  std::chrono::steady_clock::time_point start_;
  DeviceFirmware firmware_;
  std::vector<uint8_t> pending_;
  size_t read_at_ = 0;
};

}  // namespace gw::manipulator
