#include "deploy/monitor/topic_catalog.h"

#include "idl/dds/participant.h"

namespace gw::monitor {

namespace {

namespace rl = gw::rl::v2;
namespace tb = gw::tb::v2;

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class T>
class TypedTap : public TopicTap {
 public:
  TypedTap(gw::dds::Participant& participant, std::string_view topic_name, TapContent content)
      : reader_(participant.MakeReaderOnTopic<T>(topic_name, MonitorProfileFor<T>())),
        content_(content) {}

  bool Next(std::chrono::milliseconds timeout, TapSample* out) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      int64_t source_ns = 0;
      if (auto sample = reader_.TakeNext(&source_ns)) {
        out->received_s = SteadySeconds();
        out->source_stamp_s = static_cast<double>(source_ns) * 1e-9;
        out->serialized_bytes = gw::dds::SerializedSize(*sample);
        if (content_ == TapContent::kFields) {
          out->fields = FieldsOf(*sample);
        } else {
          out->fields.clear();
        }
        return true;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      reader_.WaitForData(left);
    }
  }
  int MatchedWriters() const override { return reader_.MatchedWriters(); }

 private:
  gw::dds::Reader<T> reader_;
  TapContent content_;
};

template <class T>
std::unique_ptr<TopicTap> Open(gw::dds::Participant& participant, std::string_view topic_name,
                               TapContent content) {
  return std::make_unique<TypedTap<T>>(participant, topic_name, content);
}

template <class T>
std::vector<std::string> FieldNames() {
  std::vector<std::string> names;
  for (auto& [name, value] : FieldsOf(T{})) names.push_back(name);
  return names;
}

template <class T>
TopicEntry EntryFor(std::string_view type_name) {
  return {gw::dds::TopicFor<T>().topic_name, type_name, &Open<T>, &FieldNames<T>};
}

}  // namespace

const std::vector<TopicEntry>& KnownTopics() {
  static const std::vector<TopicEntry> topics = {
      EntryFor<rl::EpisodeChunk>("gw::rl::v2::EpisodeChunk"),
      {gw::dds::kBenchEpisodeChunkTopic, "gw::rl::v2::EpisodeChunk", &Open<rl::EpisodeChunk>,
       &FieldNames<rl::EpisodeChunk>},
      EntryFor<rl::PolicyWeights>("gw::rl::v2::PolicyWeights"),
      EntryFor<rl::ActorStatus>("gw::rl::v2::ActorStatus"),
      EntryFor<rl::ActorControl>("gw::rl::v2::ActorControl"),
      EntryFor<rl::EvalResult>("gw::rl::v2::EvalResult"),
      EntryFor<rl::TrainingStats>("gw::rl::v2::TrainingStats"),
      EntryFor<rl::IngestGate>("gw::rl::v2::IngestGate"),
      EntryFor<tb::FluoroFrame>("gw::tb::v2::FluoroFrame"),
      EntryFor<tb::TrackingPoints>("gw::tb::v2::TrackingPoints"),
      EntryFor<tb::ManipulatorCommand>("gw::tb::v2::ManipulatorCommand"),
      EntryFor<tb::ManipulatorState>("gw::tb::v2::ManipulatorState"),
  };
  return topics;
}

const TopicEntry* FindTopic(std::string_view name) {
  for (const TopicEntry& entry : KnownTopics()) {
    const std::string_view topic = entry.topic_name;
    if (topic == name) return &entry;
    const size_t slash = topic.rfind('/');
    if (slash != std::string_view::npos && topic.substr(slash + 1) == name) return &entry;
  }
  return nullptr;
}

std::string KnownTopicNames() {
  std::string names;
  for (const TopicEntry& entry : KnownTopics()) {
    names += (names.empty() ? "" : ", ") + std::string(entry.topic_name);
  }
  return names;
}

std::unique_ptr<TopicTap> OpenTap(gw::dds::Participant& participant, const TopicEntry& entry,
                                  TapContent content) {
  return entry.open(participant, entry.topic_name, content);
}

}  // namespace gw::monitor
