#include "deploy/monitor/monitor_verbs.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ostream>
#include <thread>

#include "deploy/monitor/domain_graph.h"
#include "deploy/monitor/process_table.h"
#include "deploy/monitor/rate_window.h"
#include "deploy/runtime/command_line.h"
#include "deploy/runtime/shutdown_signal.h"
#include "idl/dds/participant.h"

namespace gw::monitor {

namespace {

namespace rl = gw::rl::v2;
namespace tb = gw::tb::v2;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

double Seconds(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// The end of a verb's run: its duration, or never.
class Deadline {
 public:
  explicit Deadline(double duration_s)
      : end_(duration_s > 0 ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(duration_s))
                            : Clock::time_point::max()) {}
  bool Passed() const { return gw::deploy::ShutdownSignal::Requested() || Clock::now() >= end_; }
  // At most `step`, never past the end.
  milliseconds Slice(milliseconds step) const {
    if (end_ == Clock::time_point::max()) return step;
    const auto left = std::chrono::duration_cast<milliseconds>(end_ - Clock::now());
    return std::max(milliseconds(0), std::min(step, left));
  }

 private:
  Clock::time_point end_;
};

milliseconds Millis(double seconds) { return milliseconds(static_cast<int64_t>(seconds * 1000)); }

}  // namespace

std::string CsvCell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

int ListVerb(gw::dds::Participant& participant, const VerbOptions& options, std::ostream& out) {
  // Discovery has no end to wait for: give it the time it takes on a domain, then print.
  gw::deploy::ShutdownSignal::WaitFor(Millis(options.discovery_s));
  PrintTopicTable(
      TopicTable(participant.DiscoveredParticipants(), participant.DiscoveredEndpoints()), out);
  return 0;
}

int EchoVerb(gw::dds::Participant& participant, const TopicEntry& topic, const VerbOptions& options,
             std::ostream& out) {
  const std::vector<std::string> names = topic.field_names();
  if (!options.field.empty() &&
      std::find(names.begin(), names.end(), options.field) == names.end()) {
    std::string known;
    for (const auto& name : names) known += (known.empty() ? "" : ", ") + name;
    throw gw::deploy::UsageError("--field: " + std::string(topic.topic_name) + " has no field '" +
                                 options.field + "' (its fields: " + known + ")");
  }
  auto tap = OpenTap(participant, topic);
  if (options.csv) {
    if (options.field.empty()) {
      for (size_t i = 0; i < names.size(); ++i) out << (i ? "," : "") << CsvCell(names[i]);
      out << "\n";
    } else {
      out << CsvCell(options.field) << "\n";
    }
  }
  const Deadline deadline(options.duration_s);
  TapSample sample;
  size_t printed = 0;
  while (!deadline.Passed()) {
    if (!tap->Next(deadline.Slice(milliseconds(200)), &sample)) continue;
    if (options.csv) {
      bool first = true;
      for (const auto& [name, value] : sample.fields) {
        if (!options.field.empty() && name != options.field) continue;
        out << (first ? "" : ",") << CsvCell(value);
        first = false;
      }
      out << "\n";
    } else if (!options.field.empty()) {
      for (const auto& [name, value] : sample.fields) {
        if (name == options.field) out << value << "\n";
      }
    } else {
      for (const auto& [name, value] : sample.fields) out << name << ": " << value << "\n";
      out << "---\n";
    }
    out.flush();
    ++printed;
    if (options.once) return 0;
  }
  if (options.once && printed == 0) {
    std::fprintf(stderr, "gw-monitor: no sample on %s within %.1f s (%d writer(s) matched)\n",
                 std::string(topic.topic_name).c_str(), options.duration_s, tap->MatchedWriters());
    return 1;
  }
  return 0;
}

namespace {

// Reads `topic` into a window and calls print(window) every period.
template <class Print>
int WindowVerb(gw::dds::Participant& participant, const TopicEntry& topic,
               const VerbOptions& options, std::ostream& out, Print print) {
  auto tap = OpenTap(participant, topic, TapContent::kSizeOnly);
  RateWindow window(std::max<size_t>(options.window, 2));
  const Deadline deadline(options.duration_s);
  auto next_print = Clock::now() + Millis(options.period_s);
  TapSample sample;
  while (!deadline.Passed()) {
    const auto until_print = std::max(
        milliseconds(0), std::chrono::duration_cast<milliseconds>(next_print - Clock::now()));
    if (tap->Next(deadline.Slice(std::min(until_print, milliseconds(200))), &sample)) {
      window.Add(sample.received_s, sample.serialized_bytes);
    }
    if (Clock::now() >= next_print) {
      print(window);
      out.flush();
      next_print += Millis(options.period_s);
    }
  }
  return 0;
}

}  // namespace

int HzVerb(gw::dds::Participant& participant, const TopicEntry& topic, const VerbOptions& options,
           std::ostream& out) {
  return WindowVerb(participant, topic, options, out, [&](const RateWindow& window) {
    char line[256];
    if (const auto hz = window.Hz()) {
      std::snprintf(line, sizeof line,
                    "average rate: %.3f Hz  min: %.3f Hz  max: %.3f Hz  (periods min %.4f s, max "
                    "%.4f s, std dev %.5f s)  window: %zu\n",
                    hz->mean_rate_hz, hz->min_rate_hz, hz->max_rate_hz, hz->min_period_s,
                    hz->max_period_s, hz->period_std_s, hz->window);
    } else {
      std::snprintf(line, sizeof line, "no rate yet: %zu sample(s) on %s\n", window.size(),
                    std::string(topic.topic_name).c_str());
    }
    out << line;
  });
}

int BwVerb(gw::dds::Participant& participant, const TopicEntry& topic, const VerbOptions& options,
           std::ostream& out) {
  return WindowVerb(participant, topic, options, out, [&](const RateWindow& window) {
    char line[256];
    if (const auto bw = window.Bw()) {
      std::snprintf(line, sizeof line,
                    "%.1f B/s (%.3f MB/s)  message size mean %.0f B  min %u B  max %u B  window: "
                    "%zu\n",
                    bw->bytes_per_s, bw->bytes_per_s * 1e-6, bw->mean_bytes, bw->min_bytes,
                    bw->max_bytes, bw->window);
    } else {
      std::snprintf(line, sizeof line, "no bandwidth yet: %zu sample(s) on %s\n", window.size(),
                    std::string(topic.topic_name).c_str());
    }
    out << line;
  });
}

int StatusVerb(gw::dds::Participant& participant, const VerbOptions& options, std::ostream& out) {
  const auto& profile = gw::dds::kMonitorReaderProfile;
  auto actors = participant.MakeReader<rl::ActorStatus>(profile);
  auto stats = participant.MakeReader<rl::TrainingStats>(profile);
  auto manipulator = participant.MakeReader<tb::ManipulatorState>(profile);
  auto tracking = participant.MakeReader<tb::TrackingPoints>(profile);
  auto commands =
      participant.MakeReader<tb::ManipulatorCommand>(MonitorProfileFor<tb::ManipulatorCommand>());
  auto frames = participant.MakeReader<tb::FluoroFrame>(profile);
  auto gate = participant.MakeReader<rl::IngestGate>(profile);
  ProcessTable table;
  auto drain = [&](auto& reader) {
    while (auto sample = reader.TakeNext()) table.Observe(*sample, Seconds(Clock::now()));
  };
  const Deadline deadline(options.once ? std::max(options.discovery_s, 0.1) : options.duration_s);
  auto next_print = Clock::now() + Millis(options.period_s);
  while (true) {
    const bool last = deadline.Passed();
    drain(actors), drain(stats), drain(manipulator), drain(tracking), drain(commands),
        drain(frames);
    while (auto sample = gate.TakeNext()) table.Observe(*sample);
    if (last || (!options.once && Clock::now() >= next_print)) {
      if (options.clear_screen) out << "\033[H\033[2J";
      PrintProcessTable(table.Rows(participant.DiscoveredParticipants(), Seconds(Clock::now())),
                        out);
      if (!options.once && !options.clear_screen) out << "\n";
      out.flush();
      next_print += Millis(options.period_s);
      if (last) return 0;
    }
    std::this_thread::sleep_for(deadline.Slice(milliseconds(50)));
  }
}

}  // namespace gw::monitor
