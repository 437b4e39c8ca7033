// The dashboard's HTTP server (cpp-httplib): the page and its script from the web folder,
// Chart.js from Debian's libjs-chart.js, /api/state (DashboardState::Json) and /api/frame.png.
// Nothing is fetched from the internet: every file the page uses is served here.
//
// It binds to 127.0.0.1 unless told otherwise: a dashboard is readable by anyone who reaches
// its port, and a run's curves are nobody else's business. Start() throws DashboardError when
// the port cannot be bound (in use, not allowed) or a file it serves is missing, naming it.
#pragma once

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

namespace httplib {
class Server;
}

namespace gw::monitor {

class DashboardState;

class DashboardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DashboardOptions {
  std::string bind = "127.0.0.1";
  int port = 8765;      // 0: any free port (tests)
  std::string web_dir;  // index.html, dashboard.js, dashboard.css; empty: DefaultWebDir()
  std::string chartjs_file = "/usr/share/javascript/chart.js/chart.min.js";
};

// share/gwnav/dashboard next to the running executable's bin/, else the source tree's copy.
std::string DefaultWebDir();

class DashboardServer {
 public:
  // `now_s` is the clock DashboardState::Observe is given (steady seconds).
  DashboardServer(DashboardState& state, DashboardOptions options, double (*now_s)());
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  // Binds and serves on a thread of its own; returns once it is listening.
  void Start();
  void Stop();
  int port() const { return port_; }
  const std::string& bind() const { return options_.bind; }

 private:
  DashboardState& state_;
  DashboardOptions options_;
  double (*now_s_)();
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
};

}  // namespace gw::monitor
