// The topic table: for each wire type, its DDS topic name and its QoS profile names.
//
// One row per type of idl/wire/*.idl, defined in topics.cc (the only file besides participant.cc
// that includes Fast DDS headers, so the rest of the code compiles fast). Profile names refer to
// idl/wire/qos_profiles.xml; a profile that is missing there fails loudly when an endpoint is
// created, never silently falls back to default QoS.
#pragma once

#include <cstdint>
#include <string_view>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace gw::dds {

struct TopicDescriptor {
  std::string_view topic_name;      // e.g. "gw/rl/EpisodeChunk"
  std::string_view writer_profile;  // default <data_writer> profile
  std::string_view reader_profile;  // default <data_reader> profile
  bool keyed;
  // A new Fast DDS type support object; the participant takes ownership. Its getName() is the
  // versioned type name DDS matches on ("gw::rl::v2::EpisodeChunk").
  eprosima::fastdds::dds::TopicDataType* (*make_type_support)();
};

// Specialised in topics.cc for every wire type; using any other type fails at link time.
template <class T>
const TopicDescriptor& TopicFor();

// A sample's CDR-serialised size in bytes with its encapsulation header: what it weighs on the
// wire before RTPS headers and fragmentation (for bandwidth figures). Specialised like TopicFor.
template <class T>
uint32_t SerializedSize(const T& sample);

// EpisodeChunks of testbench episodes (gw-testbench --stream-to-learner): the EpisodeChunk type
// and profiles on a topic of their own, so a learner keeps bench experience apart from the
// simulated actors' (its own assembler, its own counts).
inline constexpr std::string_view kBenchEpisodeChunkTopic = "gw/rl/BenchEpisodeChunk";

// Profile of the best-effort reader a monitor uses for any topic.
inline constexpr std::string_view kMonitorReaderProfile = "monitor_reader";

}  // namespace gw::dds
