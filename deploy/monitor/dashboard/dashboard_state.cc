#include "deploy/monitor/dashboard/dashboard_state.h"

#include <algorithm>
#include <cctype>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "deploy/monitor/dashboard/json_writer.h"
#include "deploy/monitor/sample_fields.h"
#include "idl/dds/testbench_names.h"
#include "tracker/core/image_plane.h"

namespace gw::monitor {

namespace rl = gw::rl::v2;
namespace tb = gw::tb::v2;

std::string OutcomeWord(rl::EpisodeOutcome outcome) {
  std::string word = OutcomeName(outcome);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return word;
}

namespace {

// Thins the older half of `points` once it holds more than `max_points`: the recent past keeps
// its resolution.
void Thin(std::vector<MetricsPoint>* points, size_t max_points) {
  if (points->size() <= max_points) return;
  std::vector<MetricsPoint> thinned;
  const size_t half = points->size() / 2;
  for (size_t i = 0; i < half; i += 2) thinned.push_back((*points)[i]);
  thinned.insert(thinned.end(), points->begin() + static_cast<std::ptrdiff_t>(half), points->end());
  *points = std::move(thinned);
}

}  // namespace

DashboardState::DashboardState(RunHistory history, std::string run_dir, uint32_t domain,
                               gw::config::TrackerConfig tracker)
    : run_dir_(std::move(run_dir)), domain_(domain), tracker_(std::move(tracker)) {
  Reload(std::move(history));
}

void DashboardState::Reload(RunHistory history) {
  std::lock_guard lock(mutex_);
  file_metrics_ = std::move(history.metrics);
  while (file_metrics_.size() > kMaxPoints) Thin(&file_metrics_, kMaxPoints);
  file_evaluations_ = std::move(history.evaluations);
  if (!table1_live_) table1_ = std::move(history.table1);
  // Live points the files now hold are theirs.
  const double file_wall_s = file_metrics_.empty() ? -1 : file_metrics_.back().wall_s;
  std::erase_if(live_metrics_, [&](const MetricsPoint& p) { return p.wall_s <= file_wall_s; });
  const int64_t file_round = file_evaluations_.empty() ? 0 : file_evaluations_.back().round;
  std::erase_if(live_evaluations_, [&](const EvaluationPoint& e) { return e.round <= file_round; });
}

void DashboardState::Observe(const rl::TrainingStats& stats, double now_s) {
  std::lock_guard lock(mutex_);
  stats_ = stats;
  stats_seen_s_ = now_s;
  const double last_wall_s = !live_metrics_.empty()   ? live_metrics_.back().wall_s
                             : !file_metrics_.empty() ? file_metrics_.back().wall_s
                                                      : -1;
  if (stats.wall_time_s() > last_wall_s) {
    MetricsPoint point;
    point.wall_s = stats.wall_time_s();
    point.env_steps = static_cast<double>(stats.env_steps());
    point.env_steps_per_s = stats.env_steps_per_s();
    point.updates_per_s = stats.updates_per_s();
    point.replay_transitions = static_cast<double>(stats.replay_transitions());
    point.critic_loss = stats.critic_loss();
    point.actor_loss = stats.actor_loss();
    point.q_mean = stats.q_mean();
    point.updates = static_cast<double>(stats.updates());
    point.policy_version = static_cast<double>(stats.policy_version());
    live_metrics_.push_back(point);
    Thin(&live_metrics_, kMaxPoints);
  }
  const int64_t round = static_cast<int64_t>(stats.eval_round());
  const int64_t last_round = !live_evaluations_.empty()   ? live_evaluations_.back().round
                             : !file_evaluations_.empty() ? file_evaluations_.back().round
                                                          : 0;
  if (round > last_round && stats.success_rate() >= 0) {
    live_evaluations_.push_back(
        {round, static_cast<double>(stats.env_steps()), stats.wall_time_s(), stats.success_rate()});
  }
}

void DashboardState::Observe(const rl::EvalResult& result) {
  std::lock_guard lock(mutex_);
  const int64_t round = static_cast<int64_t>(result.eval_round());
  Table1& table = live_rounds_[round];
  table.round = round;
  table.round_episodes = table1_.round_episodes;
  CountOutcome(&table, result.target_branch(), OutcomeWord(result.outcome()));
  // The newest round shown; older ones are kept only until a newer one has results.
  while (live_rounds_.size() > 2) live_rounds_.erase(live_rounds_.begin());
  table1_ = live_rounds_.rbegin()->second;
  table1_live_ = true;
}

void DashboardState::Observe(tb::FluoroFrame frame) {
  std::lock_guard lock(mutex_);
  frame_ = std::move(frame);
}

void DashboardState::Observe(const tb::TrackingPoints& points) {
  std::lock_guard lock(mutex_);
  points_ = points;
}

void DashboardState::Observe(const tb::ManipulatorState& state) {
  std::lock_guard lock(mutex_);
  manipulator_ = state;
}

void DashboardState::SetProcesses(std::vector<ProcessRow> rows) {
  std::lock_guard lock(mutex_);
  processes_ = std::move(rows);
}

namespace {

template <class Get>
void Series(JsonWriter& json, const char* name, const std::vector<MetricsPoint>& points, Get get) {
  json.Key(name).BeginArray();
  for (const MetricsPoint& p : points) {
    const double value = get(p);
    if (value < -0.5 && std::string_view(name) == "train_success") {
      json.Null();  // not known for this point
    } else {
      json.Number(value);
    }
  }
  json.EndArray();
}

void Table(JsonWriter& json, const Table1& table, bool live) {
  json.Key("table1").BeginObject();
  json.Key("round").Integer(table.round);
  json.Key("episodes").Integer(table.episodes);
  json.Key("round_episodes").Integer(table.round_episodes);
  json.Key("source").String(live ? "live" : "history");
  json.Key("rows").BeginArray();
  for (const BranchOutcomes& row : table.branches) {
    json.BeginObject();
    json.Key("branch").String(row.branch);
    json.Key("episodes").Integer(row.episodes);
    json.Key("success").Integer(row.success);
    json.Key("wrong_branch").Integer(row.wrong_branch);
    json.Key("entanglement").Integer(row.entanglement);
    json.Key("timeout").Integer(row.timeout);
    json.Key("other").Integer(row.other);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
}

}  // namespace

std::string DashboardState::Json(double now_s) const {
  std::lock_guard lock(mutex_);
  JsonWriter json;
  json.BeginObject();
  json.Key("run_dir").String(run_dir_);
  json.Key("domain").Integer(domain_);
  json.Key("learner");
  if (stats_) {
    json.BeginObject();
    json.Key("env_steps").Integer(static_cast<int64_t>(stats_->env_steps()));
    json.Key("updates").Integer(static_cast<int64_t>(stats_->updates()));
    json.Key("episodes").Integer(static_cast<int64_t>(stats_->episodes()));
    json.Key("policy_version").Integer(static_cast<int64_t>(stats_->policy_version()));
    json.Key("replay_transitions").Integer(static_cast<int64_t>(stats_->replay_transitions()));
    json.Key("live_actors").Integer(stats_->live_actors());
    json.Key("eval_round").Integer(static_cast<int64_t>(stats_->eval_round()));
    json.Key("success_rate").Number(stats_->success_rate());
    json.Key("env_steps_per_s").Number(stats_->env_steps_per_s());
    json.Key("updates_per_s").Number(stats_->updates_per_s());
    json.Key("wall_time_s").Number(stats_->wall_time_s());
    json.Key("age_s").Number(now_s - stats_seen_s_);
    json.EndObject();
  } else {
    json.Null();
  }
  std::vector<MetricsPoint> metrics = file_metrics_;
  metrics.insert(metrics.end(), live_metrics_.begin(), live_metrics_.end());
  std::vector<EvaluationPoint> evaluations = file_evaluations_;
  evaluations.insert(evaluations.end(), live_evaluations_.begin(), live_evaluations_.end());
  json.Key("metrics").BeginObject();
  Series(json, "wall_s", metrics, [](const MetricsPoint& p) { return p.wall_s; });
  Series(json, "env_steps", metrics, [](const MetricsPoint& p) { return p.env_steps; });
  Series(json, "env_steps_per_s", metrics, [](const MetricsPoint& p) { return p.env_steps_per_s; });
  Series(json, "updates_per_s", metrics, [](const MetricsPoint& p) { return p.updates_per_s; });
  Series(json, "replay_transitions", metrics,
         [](const MetricsPoint& p) { return p.replay_transitions; });
  Series(json, "critic_loss", metrics, [](const MetricsPoint& p) { return p.critic_loss; });
  Series(json, "actor_loss", metrics, [](const MetricsPoint& p) { return p.actor_loss; });
  Series(json, "q_mean", metrics, [](const MetricsPoint& p) { return p.q_mean; });
  Series(json, "train_success", metrics, [](const MetricsPoint& p) { return p.train_success; });
  json.EndObject();
  json.Key("evaluations").BeginArray();
  for (const EvaluationPoint& e : evaluations) {
    json.BeginObject();
    json.Key("round").Integer(e.round);
    json.Key("env_steps").Number(e.env_steps);
    json.Key("wall_s").Number(e.wall_s);
    json.Key("success").Number(e.success);
    json.EndObject();
  }
  json.EndArray();
  Table(json, table1_, table1_live_);
  json.Key("processes").BeginArray();
  for (const ProcessRow& row : processes_) {
    json.BeginObject();
    json.Key("role").String(row.role);
    json.Key("id").String(row.id);
    json.Key("state").String(row.state);
    json.Key("heartbeat_age_s");
    row.heartbeat_age_s < 0 ? json.Null() : json.Number(row.heartbeat_age_s);
    json.Key("episodes");
    row.episodes < 0 ? json.Null() : json.Integer(row.episodes);
    json.Key("env_steps_per_s");
    row.env_steps_per_s < 0 ? json.Null() : json.Number(row.env_steps_per_s);
    json.Key("versions_behind");
    row.versions_behind < 0 ? json.Null() : json.Integer(row.versions_behind);
    json.Key("host").String(row.host);
    json.Key("pid").Integer(row.pid);
    json.EndObject();
  }
  json.EndArray();
  json.Key("testbench");
  if (frame_ || manipulator_ || points_) {
    json.BeginObject();
    json.Key("frame_seq");
    frame_ ? json.Integer(static_cast<int64_t>(frame_->frame_seq())) : json.Null();
    json.Key("tracking");
    if (points_) {
      json.BeginObject();
      json.Key("frame_seq").Integer(static_cast<int64_t>(points_->frame_seq()));
      json.Key("tip_valid").Bool(points_->tip_valid());
      json.Key("confidence").Number(points_->confidence());
      json.Key("tip_branch").String(points_->tip_branch());
      json.Key("reason").String(points_->reason());
      json.Key("points").Integer(static_cast<int64_t>(points_->points_image_mm().size() / 2));
      json.EndObject();
    } else {
      json.Null();
    }
    json.Key("manipulator");
    if (manipulator_) {
      json.BeginObject();
      json.Key("mode").String(gw::dds::ManipulatorModeName(manipulator_->mode()));
      json.Key("homed").Bool(manipulator_->homed());
      json.Key("estop_latched").Bool(manipulator_->estop_latched());
      json.Key("inserted_mm").Number(manipulator_->inserted_mm());
      json.Key("rotation_rad").Number(manipulator_->rotation_rad());
      json.Key("translation_speed_mm_s").Number(manipulator_->translation_speed_mm_s());
      json.Key("rotation_speed_rad_s").Number(manipulator_->rotation_speed_rad_s());
      json.Key("operator_in_control").Bool(manipulator_->operator_in_control());
      json.Key("fault").String(manipulator_->fault());
      json.Key("reason").String(manipulator_->reason());
      json.EndObject();
    } else {
      json.Null();
    }
    json.EndObject();
  } else {
    json.Null();
  }
  json.EndObject();
  return json.text();
}

std::optional<std::string> DashboardState::FramePng() {
  std::lock_guard lock(mutex_);
  if (!frame_) return std::nullopt;
  if (png_frame_seq_ == frame_->frame_seq()) return png_;
  const tb::FluoroFrame& f = *frame_;
  const int type = f.format() == tb::PIXEL_MONO16 ? CV_16UC1 : CV_8UC1;
  const size_t bytes = static_cast<size_t>(f.width()) * f.height() * (type == CV_16UC1 ? 2 : 1);
  if (f.pixels().size() != bytes) return std::nullopt;  // a malformed frame is not drawn
  cv::Mat raw(f.height(), f.width(), type, const_cast<uint8_t*>(f.pixels().data()));
  cv::Mat oriented, gray, bgr;
  gw::tracker::OrientFrame(raw, tracker_.orientation(), &oriented);
  if (type == CV_16UC1) {
    oriented.convertTo(gray, CV_8UC1, 1.0 / 256.0);
  } else {
    gray = oriented;
  }
  // A detector frame can be 1024 or more pixels wide: the page shows it smaller, and a PNG of
  // a quarter of the pixels encodes four times faster.
  const double scale = std::min(1.0, static_cast<double>(kMaxFrameWidth) / gray.cols);
  if (scale < 1.0) cv::resize(gray, gray, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  if (points_ && points_->tip_valid() && points_->points_image_mm().size() >= 2) {
    const gw::tracker::ImagePlane plane(tracker_);
    std::vector<cv::Point> wire;
    const auto& mm = points_->points_image_mm();
    for (size_t i = 0; i + 1 < mm.size(); i += 2) {
      const auto px = plane.ToPixel({mm[i], mm[i + 1]});
      wire.emplace_back(static_cast<int>(px.x() * scale), static_cast<int>(px.y() * scale));
    }
    cv::polylines(bgr, wire, false, cv::Scalar(0, 200, 255), 2, cv::LINE_AA);
    cv::circle(bgr, wire.front(), 6, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  }
  std::vector<uchar> encoded;
  if (!cv::imencode(".png", bgr, encoded)) return std::nullopt;
  png_.assign(encoded.begin(), encoded.end());
  png_frame_seq_ = f.frame_seq();
  return png_;
}

}  // namespace gw::monitor
