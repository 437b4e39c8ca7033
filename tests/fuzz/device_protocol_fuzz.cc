// Fuzz target: the device protocol from both ends, fed arbitrary bytes in arbitrary chunks at
// arbitrary times. The host's FrameDecoder and every payload parser; and the device firmware
// (the side a real device, the emulator and the twin run), whose motion must stay inside its
// limits whatever it is sent: finite, and its speeds within the device's maxima. Input: records
// [dt_ms u8][length u8][bytes].
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "manipulator_agent/device/device_firmware.h"
#include "manipulator_agent/device/motion_model.h"
#include "manipulator_agent/protocol/frame_codec.h"
#include "manipulator_agent/protocol/messages.h"
#include "tests/fuzz/fuzz_input.h"

namespace p = gw::manipulator::protocol;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const gw::manipulator::RampMotionSettings limits;
  gw::manipulator::DeviceFirmware firmware(
      std::make_unique<gw::manipulator::RampMotionModel>(limits),
      gw::manipulator::FirmwareSettings{}, 0);
  p::FrameDecoder host;
  gw::fuzz::FuzzInput input(data, size);
  int64_t now_ms = 0;
  while (input.remaining() > 0) {
    now_ms += input.Byte();
    const std::string_view bytes = input.Take(input.Byte());
    const auto* raw = reinterpret_cast<const uint8_t*>(bytes.data());
    host.Feed(raw, bytes.size(), now_ms);
    while (const std::optional<p::Frame> frame = host.Next(now_ms)) {
      (void)p::ParseHello(*frame);
      (void)p::ParseVelocity(*frame);
      (void)p::ParseSetWatchdog(*frame);
      (void)p::ParseAck(*frame);
      (void)p::ParseNak(*frame);
      (void)p::ParseHelloReply(*frame);
      (void)p::ParseStatus(*frame);
      (void)p::TypeName(frame->type);
    }
    firmware.Receive(raw, bytes.size(), now_ms);
    firmware.Tick(now_ms);
    (void)firmware.TakeOutput();
    const gw::manipulator::MotionState m = firmware.motion();
    if (!std::isfinite(m.inserted_mm) || !std::isfinite(m.rotation_rad) ||
        !(std::abs(m.translation_speed_mm_s) <= limits.max_translation_speed_mm_s + 1e-9) ||
        !(std::abs(m.rotation_speed_rad_s) <= limits.max_rotation_speed_rad_s + 1e-9)) {
      __builtin_trap();
    }
  }
  return 0;
}
