// The gw-manipulator process: ManipulatorCommand and TrackingPoints from the DDS domain, through
// the safety layer (safety/safety_supervisor.h), to the device backend (a serial device, or the
// simulated one: the same protocol in-process), and ManipulatorState back at state_period_s.
//
// One loop at control_period_s: every waiting command (in order), the newest tracking, the
// device's status; the safety layer's set-point to the device; the state when it is due.
// Commands whose `source` is "policy" are the policy's, any other source ("teleop", "safety",
// "operator") an operator's; who may write at all is the transport's business (ownership
// strength today; DDS Security permissions for the secure profile). A command with seq 1 is a
// writer's first: that source's sequence numbers start afresh (a restarted process).
//
// SIGUSR1 (local_estop_requested) latches the e-stop. On stop (stop_requested) the device gets
// STOP before the process ends.
#pragma once

#include <functional>

#include "idl/config/manipulator_agent.pb.h"

namespace gw::manipulator {

struct ManipulatorNodeOptions {
  gw::config::ManipulatorAgentConfig config;
  std::function<bool()> stop_requested = [] { return false; };
  std::function<bool()> local_estop_requested = [] { return false; };
};

// Throws gw::dds::DdsError, LinkError (a serial port that cannot be opened).
void RunManipulatorNode(const ManipulatorNodeOptions& options);

}  // namespace gw::manipulator
