#include "idl/dds/testbench_names.h"

namespace gw::dds {

const char* ManipulatorModeName(gw::tb::v2::ManipulatorMode mode) {
  namespace tb = gw::tb::v2;
  switch (mode) {
    case tb::MANIPULATOR_IDLE:
      return "IDLE";
    case tb::MANIPULATOR_HOMING:
      return "HOMING";
    case tb::MANIPULATOR_MOVING:
      return "MOVING";
    case tb::MANIPULATOR_WATCHDOG_STOP:
      return "WATCHDOG_STOP";
    case tb::MANIPULATOR_ESTOP:
      return "ESTOP";
    case tb::MANIPULATOR_FAULT:
      return "FAULT";
  }
  return "?";
}

}  // namespace gw::dds
