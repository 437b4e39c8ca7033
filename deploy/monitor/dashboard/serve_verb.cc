#include "deploy/monitor/dashboard/serve_verb.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <ostream>
#include <thread>

#include "deploy/monitor/dashboard/dashboard_state.h"
#include "deploy/monitor/topic_catalog.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/dds/participant.h"

namespace gw::monitor {

namespace {

namespace rl = gw::rl::v2;
namespace tb = gw::tb::v2;
using Clock = std::chrono::steady_clock;

double SteadySeconds() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

}  // namespace

int ServeVerb(gw::dds::Participant& participant, const ServeOptions& options, std::ostream& out) {
  const size_t history_points = options.history.metrics.size();
  DashboardState state(options.history, options.run_dir, participant.domain_id(), options.tracker);
  DashboardServer server(state, options.dashboard, &SteadySeconds);
  server.Start();
  out << "gw-monitor: dashboard at http://" << server.bind() << ":" << server.port() << "/ ("
      << (options.run_dir.empty() ? std::string("no run directory: live data only")
                                  : options.run_dir + ", " + std::to_string(history_points) +
                                        " metrics rows of history")
      << ", domain " << participant.domain_id() << ")" << std::endl;

  const auto& profile = gw::dds::kMonitorReaderProfile;
  auto stats = participant.MakeReader<rl::TrainingStats>(profile);
  auto results = participant.MakeReader<rl::EvalResult>(profile);
  auto actors = participant.MakeReader<rl::ActorStatus>(profile);
  auto frames = participant.MakeReader<tb::FluoroFrame>(profile);
  auto points = participant.MakeReader<tb::TrackingPoints>(profile);
  auto manipulator = participant.MakeReader<tb::ManipulatorState>(profile);
  auto commands =
      participant.MakeReader<tb::ManipulatorCommand>(MonitorProfileFor<tb::ManipulatorCommand>());
  ProcessTable processes;
  const auto end = options.duration_s > 0
                       ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(options.duration_s))
                       : Clock::time_point::max();
  auto next_table = Clock::now();
  auto next_reload = Clock::now() + std::chrono::seconds(5);
  bool reload_failed = false;
  while (!gw::deploy::ShutdownSignal::Requested() && Clock::now() < end) {
    const double now = SteadySeconds();
    while (auto s = stats.TakeNext()) {
      state.Observe(*s, now);
      processes.Observe(*s, now);
    }
    while (auto r = results.TakeNext()) state.Observe(*r);
    while (auto a = actors.TakeNext()) processes.Observe(*a, now);
    std::optional<tb::FluoroFrame> newest;
    while (auto f = frames.TakeNext()) newest = std::move(f);
    if (newest) {
      processes.Observe(*newest, now);
      state.Observe(std::move(*newest));
    }
    while (auto p = points.TakeNext()) {
      processes.Observe(*p, now);
      state.Observe(*p);
    }
    while (auto m = manipulator.TakeNext()) {
      processes.Observe(*m, now);
      state.Observe(*m);
    }
    while (auto c = commands.TakeNext()) processes.Observe(*c, now);
    if (!options.run_dir.empty() && Clock::now() >= next_reload) {
      // The files have what the topics lack (training success) and what a best-effort reader
      // missed; a file caught mid-write is read again next time.
      try {
        state.Reload(LoadRunHistory(options.run_dir));
        reload_failed = false;
      } catch (const std::exception& error) {
        if (!reload_failed) spdlog::warn("cannot reload {}: {}", options.run_dir, error.what());
        reload_failed = true;
      }
      next_reload += std::chrono::seconds(5);
    }
    if (Clock::now() >= next_table) {
      state.SetProcesses(processes.Rows(participant.DiscoveredParticipants(), now));
      next_table += std::chrono::seconds(1);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  server.Stop();
  return 0;
}

}  // namespace gw::monitor
