// The dashboard in a real browser: a 2-actor cluster trains on this test's domain with short
// evaluation rounds, gw-monitor serve reads it and its run directory, and headless Chromium
// loads the page: the DOM must show the learner, both actors, the evaluation rounds and Table 1,
// and the screenshot must have the curves drawn in their colours. Bad input (a run directory
// that does not exist, a port in use) ends serve with a message and nothing left running.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <string>
#include <thread>

#include "tests/support/child_process.h"
#include "tests/support/edited_config.h"

namespace t = gw::testing;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

size_t Count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Headless Chromium with its profile, caches and HOME inside `dir`, and none of its background
// traffic (updates, sync, metrics): the page is the only thing it loads.
std::vector<std::string> Chromium(const std::string& dir, std::vector<std::string> args) {
  std::vector<std::string> argv = {"/usr/bin/env",
                                   "HOME=" + dir,
                                   "/usr/bin/chromium",
                                   "--headless",
                                   "--no-sandbox",  // the tests run as root
                                   "--disable-gpu",
                                   "--user-data-dir=" + dir + "/chromium-profile",
                                   "--no-first-run",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--disable-sync",
                                   "--disable-extensions",
                                   "--disable-crash-reporter",
                                   "--metrics-recording-only",
                                   "--virtual-time-budget=8000",
                                   "--hide-scrollbars"};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// Pixels within `tolerance` of an RGB colour.
int PixelsNear(const cv::Mat& bgr, int r, int g, int b, int tolerance = 40) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - r) + std::abs(p[1] - g) + std::abs(p[0] - b) <= tolerance) ++n;
    }
  }
  return n;
}

}  // namespace

TEST(DashboardBrowser, ThePageOfARunningClusterShowsItsCurvesProcessesAndTable1) {
  const std::string dir = t::MakeTempDir("dashboard_browser");
  const std::string domain = std::to_string(t::TestDomain());
  // Rounds of 12 evaluation episodes every 40 training episodes: the first within a minute.
  const std::string config = dir + "/learner.pbtxt";
  t::WriteDefaultConfigWith("learner", "every_training_episodes: 750",
                            "every_training_episodes: 40", config);
  {
    std::ifstream in(config);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = text.find("  episodes: 150");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 15, "  episodes: 12");
    std::ofstream(config) << text;
  }
  const std::string run = dir + "/run";
  t::ChildProcess cluster(
      {"/bin/bash", t::SourceDir() + "/deploy/cluster.sh", "up", "--actors", "2", "--domain",
       domain, "--config", config, "--run-dir", run, "--max-wall-s", "200"},
      dir + "/cluster.log");
  // History first: the page must start with what the run directory holds.
  const auto start = Clock::now();
  while (Count(t::ReadFile(run + "/evaluations.csv"), "\n") < 2) {
    ASSERT_LT(Clock::now() - start, 150s) << cluster.Output();
    ASSERT_FALSE(cluster.WaitExit(0ms).has_value()) << cluster.Output();
    std::this_thread::sleep_for(500ms);
  }
  t::ChildProcess serve(
      {t::Executable("gw-monitor"), "serve", "--run-dir", run, "--port", "0", "--domain", domain},
      dir + "/serve.log");
  ASSERT_TRUE(serve.WaitForOutput("/ (", 30s)) << serve.Output();
  std::smatch match;
  const std::string banner = serve.Output();
  ASSERT_TRUE(std::regex_search(banner, match, std::regex("http://127\\.0\\.0\\.1:([0-9]+)/")))
      << banner;
  const int port = std::stoi(match[1]);
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/";

  // Live: the learner's stats and both actors' heartbeats reached the dashboard.
  httplib::Client client("127.0.0.1", port);
  std::string state;
  while (true) {
    auto response = client.Get("/api/state");
    if (response && response->status == 200) state = response->body;
    if (state.find("\"learner\":{") != std::string::npos &&
        Count(state, "\"role\":\"actor_worker\"") == 2 &&
        state.find("\"state\":\"TRAINING\"") != std::string::npos) {
      break;
    }
    ASSERT_LT(Clock::now() - start, 240s) << state << serve.Output();
    std::this_thread::sleep_for(500ms);
  }

  t::ChildProcess dump(Chromium(dir, {"--dump-dom", url}), dir + "/dom.html");
  ASSERT_EQ(dump.WaitExit(90s), std::optional<int>(0)) << dump.Output();
  const std::string dom = dump.Output();
  EXPECT_NE(dom.find("<body data-state=\"live\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("data-learner=\"seen\""), std::string::npos);
  EXPECT_EQ(Count(dom, "<tr data-role=\"actor_worker\""), 2u) << dom;
  EXPECT_EQ(Count(dom, "<tr data-role=\"learner\""), 1u);
  EXPECT_NE(dom.find("<tr data-branch=\"all\" class=\"all\">"), std::string::npos) << dom;
  EXPECT_TRUE(std::regex_search(dom, match, std::regex("data-evaluation-points=\"([0-9]+)\"")));
  EXPECT_GE(std::stoi(match[1]), 1);
  EXPECT_TRUE(std::regex_search(dom, match, std::regex("data-metrics-points=\"([0-9]+)\"")));
  EXPECT_GE(std::stoi(match[1]), 2);
  EXPECT_NE(dom.find("Table 1: evaluation round "), std::string::npos);

  const std::string png = dir + "/dashboard.png";
  t::ChildProcess shot(Chromium(dir, {"--window-size=1500,1400", "--screenshot=" + png, url}),
                       dir + "/screenshot.log");
  ASSERT_EQ(shot.WaitExit(90s), std::optional<int>(0)) << shot.Output();
  const cv::Mat image = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << shot.Output();
  EXPECT_EQ(image.cols, 1500);
  EXPECT_EQ(image.rows, 1400);
  // Each curve in its colour (dashboard.js): the env steps/s line, the replay line, the
  // evaluation points.
  EXPECT_GT(PixelsNear(image, 0xd9, 0x77, 0x06), 100) << "no env steps/s curve";
  EXPECT_GT(PixelsNear(image, 0x08, 0x91, 0xb2), 100) << "no replay curve";
  EXPECT_GT(PixelsNear(image, 0x25, 0x63, 0xeb), 20) << "no evaluation points";

  serve.Signal(SIGTERM);
  EXPECT_EQ(serve.WaitExit(30s), std::optional<int>(0)) << serve.Output();
  cluster.Signal(SIGTERM);
  EXPECT_EQ(cluster.WaitExit(90s), std::optional<int>(0)) << cluster.Output();
}

TEST(DashboardBrowser, BadInputEndsServeWithAMessageAndNothingRunning) {
  const std::string dir = t::MakeTempDir("dashboard_bad");
  const std::string domain = std::to_string(t::TestDomain());
  t::ChildProcess missing({t::Executable("gw-monitor"), "serve", "--run-dir", dir + "/no-run",
                           "--port", "0", "--domain", domain},
                          dir + "/missing.log");
  EXPECT_EQ(missing.WaitExit(30s), std::optional<int>(2)) << missing.Output();
  EXPECT_NE(missing.Output().find(dir + "/no-run does not exist"), std::string::npos)
      << missing.Output();
  EXPECT_EQ(missing.Output().find("dashboard at"), std::string::npos);

  // A port someone else listens on.
  const int busy = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(busy, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(busy, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(busy, 1), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(::getsockname(busy, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string port = std::to_string(ntohs(address.sin_port));
  t::ChildProcess in_use({t::Executable("gw-monitor"), "serve", "--port", port, "--domain", domain},
                         dir + "/in_use.log");
  EXPECT_EQ(in_use.WaitExit(30s), std::optional<int>(1)) << in_use.Output();
  EXPECT_NE(in_use.Output().find("cannot listen on 127.0.0.1:" + port + ": the port is in use"),
            std::string::npos)
      << in_use.Output();
  ::close(busy);
}
