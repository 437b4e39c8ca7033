// `gw-monitor serve`: the live web dashboard of a domain, with a run directory's history.
//
// The caller loads the history and the tracker config before it joins the domain (a run
// directory that does not exist is an InputError of LoadRunHistory, and nothing is started).
// ServeVerb binds the port (DashboardError if it cannot), prints the address, then reads the
// domain best effort until SIGINT/SIGTERM or duration_s: TrainingStats, EvalResult, the process
// table's topics, and the testbench's FluoroFrame, TrackingPoints and ManipulatorState.
#pragma once

#include <iosfwd>
#include <string>

#include "deploy/monitor/dashboard/dashboard_server.h"
#include "deploy/monitor/dashboard/run_history.h"
#include "idl/config/tracker.pb.h"

namespace gw::dds {
class Participant;
}

namespace gw::monitor {

struct ServeOptions {
  std::string run_dir;                // empty: live data only
  RunHistory history;                 // LoadRunHistory(run_dir)
  gw::config::TrackerConfig tracker;  // where the tracked points lie on a frame
  DashboardOptions dashboard;
  double duration_s = 0;  // 0: until a signal
};

int ServeVerb(gw::dds::Participant& participant, const ServeOptions& options, std::ostream& out);

}  // namespace gw::monitor
