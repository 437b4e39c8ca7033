#include "deploy/monitor/dashboard/dashboard_server.h"

#include <httplib.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "deploy/monitor/dashboard/dashboard_state.h"

namespace gw::monitor {

namespace {

std::string ReadWhole(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw DashboardError("dashboard file not found: " + path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

std::string DefaultWebDir() {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const auto beside = exe.parent_path().parent_path() / "share/gwnav/dashboard";
    if (std::filesystem::is_regular_file(beside / "index.html")) return beside.string();
  }
  return GWNAV_SOURCE_DASHBOARD_DIR;
}

DashboardServer::DashboardServer(DashboardState& state, DashboardOptions options, double (*now_s)())
    : state_(state), options_(std::move(options)), now_s_(now_s) {
  if (options_.web_dir.empty()) options_.web_dir = DefaultWebDir();
}

DashboardServer::~DashboardServer() { Stop(); }

void DashboardServer::Start() {
  // Read once: a file missing is an error at start, not a 404 in the browser later.
  const std::string index = ReadWhole(options_.web_dir + "/index.html");
  const std::string script = ReadWhole(options_.web_dir + "/dashboard.js");
  const std::string style = ReadWhole(options_.web_dir + "/dashboard.css");
  std::string chartjs;
  try {
    chartjs = ReadWhole(options_.chartjs_file);
  } catch (const DashboardError&) {
    throw DashboardError("Chart.js not found at " + options_.chartjs_file +
                         " (Debian package libjs-chart.js; deploy/setup.sh installs it)");
  }
  server_ = std::make_unique<httplib::Server>();
  auto serve = [](std::string body, std::string type) {
    return [body = std::move(body), type = std::move(type)](const httplib::Request&,
                                                            httplib::Response& response) {
      response.set_content(body, type.c_str());
    };
  };
  server_->Get("/", serve(index, "text/html; charset=utf-8"));
  server_->Get("/index.html", serve(index, "text/html; charset=utf-8"));
  server_->Get("/dashboard.js", serve(script, "application/javascript"));
  server_->Get("/dashboard.css", serve(style, "text/css"));
  server_->Get("/chart.min.js", serve(chartjs, "application/javascript"));
  server_->Get("/api/state", [this](const httplib::Request&, httplib::Response& response) {
    response.set_header("Cache-Control", "no-store");
    response.set_content(state_.Json(now_s_()), "application/json");
  });
  server_->Get("/api/frame.png", [this](const httplib::Request&, httplib::Response& response) {
    response.set_header("Cache-Control", "no-store");
    if (auto png = state_.FramePng()) {
      response.set_content(*png, "image/png");
    } else {
      response.status = 404;
      response.set_content("no fluoroscopy frame on the domain yet", "text/plain");
    }
  });
  if (options_.port == 0) {
    port_ = server_->bind_to_any_port(options_.bind);
    if (port_ <= 0) {
      throw DashboardError("cannot listen on " + options_.bind +
                           " (any port): is it an "
                           "address of this machine?");
    }
  } else {
    if (!server_->bind_to_port(options_.bind, options_.port)) {
      throw DashboardError("cannot listen on " + options_.bind + ":" +
                           std::to_string(options_.port) +
                           ": the port is in use (another gw-monitor serve?) or the address is "
                           "not this machine's; choose --port or --bind");
    }
    port_ = options_.port;
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

void DashboardServer::Stop() {
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace gw::monitor
