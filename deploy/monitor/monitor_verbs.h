// The verbs of gw-monitor, each on a participant the caller made, printing to `out`:
//
//   list    every topic on the domain: type, writers, readers, the processes behind them
//   echo    a topic's samples as fields (sample_fields.h), all of them, one (--field), or CSV
//   hz      a topic's rate over a window of samples (rate_window.h), printed every period
//   bw      its bandwidth and message sizes, likewise
//   status  the live process table (process_table.h), redrawn every period
//
// Every verb reads best effort (topic_catalog.h), so a monitor never slows a writer. Each runs
// until `duration_s` has passed (0: no limit) or SIGINT/SIGTERM (ShutdownSignal), and returns
// the exit code: 0, or 1 when `echo --once` saw no sample in time (the message says how many
// writers it matched, which tells a quiet writer from a missing one).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

#include "deploy/monitor/topic_catalog.h"

namespace gw::dds {
class Participant;
}

namespace gw::monitor {

struct VerbOptions {
  double duration_s = 0;      // 0: until a signal
  double discovery_s = 2;     // list, status --once: how long discovery may take before printing
  double period_s = 1;        // hz, bw, status: print period
  bool once = false;          // echo: the first sample only; status: one table, then exit
  std::string field;          // echo: only this field's value
  bool csv = false;           // echo: a CSV header, then one row per sample
  size_t window = 100;        // hz, bw: samples in the window
  bool clear_screen = false;  // status: redraw in place (a terminal)
};

int ListVerb(gw::dds::Participant& participant, const VerbOptions& options, std::ostream& out);
int EchoVerb(gw::dds::Participant& participant, const TopicEntry& topic, const VerbOptions& options,
             std::ostream& out);
int HzVerb(gw::dds::Participant& participant, const TopicEntry& topic, const VerbOptions& options,
           std::ostream& out);
int BwVerb(gw::dds::Participant& participant, const TopicEntry& topic, const VerbOptions& options,
           std::ostream& out);
int StatusVerb(gw::dds::Participant& participant, const VerbOptions& options, std::ostream& out);

// A CSV cell: quoted (with doubled quotes) when it holds a comma, a quote or a line break.
std::string CsvCell(const std::string& text);

}  // namespace gw::monitor
