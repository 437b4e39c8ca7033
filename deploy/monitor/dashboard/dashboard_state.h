// What the dashboard shows, gathered from a run's history and from the domain's topics, and
// served as one JSON document (/api/state) and the newest fluoroscopy frame as a PNG
// (/api/frame.png).
//
// The history (run_history.h) is loaded at start and again whenever the caller reloads it (the
// run directory has what TrainingStats lacks, the training success); live samples extend it:
// TrainingStats adds a metrics point per wall time newer than the history's last and an
// evaluation point per round newer than the history's last (its eval_round and success_rate),
// EvalResult fills Table 1 of the newest round it names, the process table comes from the
// monitor's ProcessTable, and FluoroFrame, TrackingPoints and ManipulatorState are the
// testbench panel. Series keep at most kMaxPoints points: past that, every other point of the
// older half is dropped, so a day-long run still draws in a browser.
// Thread-safety: every method may be called from any thread (one mutex); the DDS loop writes,
// the HTTP threads read.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "deploy/monitor/dashboard/run_history.h"
#include "deploy/monitor/process_table.h"
#include "gw_rl.h"
#include "gw_tb.h"
#include "idl/config/tracker.pb.h"

namespace gw::monitor {

class DashboardState {
 public:
  static constexpr size_t kMaxPoints = 5000;

  // `tracker` places the tracked points on the frame (its image plane and orientation).
  DashboardState(RunHistory history, std::string run_dir, uint32_t domain,
                 gw::config::TrackerConfig tracker);

  // The run directory's history again (newer rows since the last load).
  void Reload(RunHistory history);
  void Observe(const gw::rl::v2::TrainingStats& stats, double now_s);
  void Observe(const gw::rl::v2::EvalResult& result);
  void Observe(gw::tb::v2::FluoroFrame frame);
  void Observe(const gw::tb::v2::TrackingPoints& points);
  void Observe(const gw::tb::v2::ManipulatorState& state);
  void SetProcesses(std::vector<ProcessRow> rows);

  // The whole state as JSON (see docs in the page's dashboard.js for the fields), at `now_s` on
  // the clock Observe() was given.
  std::string Json(double now_s) const;
  // The newest frame with the tracked wire drawn on it, PNG-encoded, at most kMaxFrameWidth
  // pixels wide; nullopt before the first frame. Encoded once per frame.
  static constexpr int kMaxFrameWidth = 640;
  std::optional<std::string> FramePng();

 private:
  mutable std::mutex mutex_;
  std::string run_dir_;
  uint32_t domain_;
  gw::config::TrackerConfig tracker_;
  std::vector<MetricsPoint> file_metrics_, live_metrics_;
  std::vector<EvaluationPoint> file_evaluations_, live_evaluations_;
  Table1 table1_;
  bool table1_live_ = false;
  std::optional<gw::rl::v2::TrainingStats> stats_;
  double stats_seen_s_ = 0;
  std::map<int64_t, Table1> live_rounds_;  // eval_round -> its results so far
  std::vector<ProcessRow> processes_;
  std::optional<gw::tb::v2::FluoroFrame> frame_;
  std::optional<gw::tb::v2::TrackingPoints> points_;
  std::optional<gw::tb::v2::ManipulatorState> manipulator_;
  uint64_t png_frame_seq_ = UINT64_MAX;
  std::string png_;
};

// An outcome as the run directory spells it ("success", "wrong_branch", ...).
std::string OutcomeWord(gw::rl::v2::EpisodeOutcome outcome);

}  // namespace gw::monitor
