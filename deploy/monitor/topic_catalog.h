// The topics a monitor knows how to read: every row of the topic table (idl/dds/topics.cc) plus
// the bench's EpisodeChunk topic, each with its wire type, and a tap that reads it.
//
// A tap is a best-effort, volatile reader (the "monitor_reader" profile; for ManipulatorCommand,
// whose writers own it exclusively, "monitor_exclusive_reader"): it matches every writer's QoS
// and never holds a reliable writer back, at the price of missing samples a busy
// writer sends faster than the monitor takes them, and of seeing no history (a late joiner gets
// the next sample, not the last). Each sample comes out as its fields (sample_fields.h), its
// serialised size and when it arrived.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "deploy/monitor/sample_fields.h"
#include "idl/dds/topics.h"

namespace gw::dds {
class Participant;
}

namespace gw::monitor {

struct TapSample {
  double received_s = 0;      // steady clock, seconds
  double source_stamp_s = 0;  // the writer's clock at write time, seconds since the epoch
  uint32_t serialized_bytes = 0;
  Fields fields;  // empty from a tap opened for TapContent::kSizeOnly
};

// What a tap makes of each sample: its fields (echo), or only its size and times (hz, bw),
// which spares formatting every field of every sample: a third of the CPU hz spends on a
// cluster's EpisodeChunks.
enum class TapContent { kFields, kSizeOnly };

class TopicTap {
 public:
  virtual ~TopicTap() = default;
  // Waits up to timeout for the next sample; false if none came.
  virtual bool Next(std::chrono::milliseconds timeout, TapSample* sample) = 0;
  virtual int MatchedWriters() const = 0;
};

struct TopicEntry {
  std::string_view topic_name;  // "gw/rl/EpisodeChunk"
  std::string_view type_name;   // "gw::rl::v2::EpisodeChunk"
  std::unique_ptr<TopicTap> (*open)(gw::dds::Participant& participant, std::string_view topic_name,
                                    TapContent content);
  std::vector<std::string> (*field_names)();  // FieldsOf()'s names, in order
};

// The monitor's reader profile for topic T (idl/wire/qos_profiles.xml).
template <class T>
std::string_view MonitorProfileFor() {
  if constexpr (std::is_same_v<T, gw::tb::v2::ManipulatorCommand>) {
    return "monitor_exclusive_reader";
  } else {
    return gw::dds::kMonitorReaderProfile;
  }
}

// Every known topic, in the order of the topic table.
const std::vector<TopicEntry>& KnownTopics();

// The entry for a full topic name ("gw/tb/FluoroFrame") or its last part ("FluoroFrame",
// also "BenchEpisodeChunk"); nullptr if none matches.
const TopicEntry* FindTopic(std::string_view name);

// The known topic names, comma separated, for error messages.
std::string KnownTopicNames();

// A tap on `entry`'s topic.
std::unique_ptr<TopicTap> OpenTap(gw::dds::Participant& participant, const TopicEntry& entry,
                                  TapContent content = TapContent::kFields);

}  // namespace gw::monitor
