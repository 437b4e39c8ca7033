// Names of the testbench wire enums (gw_tb.idl) for logs and consoles: one spelling everywhere.
#pragma once

#include "gw_tb.h"

namespace gw::dds {

// "IDLE", "HOMING", "MOVING", "WATCHDOG_STOP", "ESTOP", "FAULT"; "?" for a value of no name.
const char* ManipulatorModeName(gw::tb::v2::ManipulatorMode mode);

}  // namespace gw::dds
