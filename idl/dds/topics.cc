// The topic table (see topics.h). Topic names follow "gw/<module>/<Type>"; the version lives in
// the type name (gw::rl::v2::...), so v1 and v2 of a type can share a domain during a migration.
#include "idl/dds/topics.h"

#include "gw_rlPubSubTypes.h"
#include "gw_tbPubSubTypes.h"
#include "idl/dds/checked_type_support.h"

namespace gw::dds {
namespace {

template <class PubSub>
eprosima::fastdds::dds::TopicDataType* Make() {
  return new CheckedTypeSupport<PubSub>();
}

}  // namespace

// Module is the versioned module, e.g. rl::v2.
#define GW_TOPIC(Module, Type, topic, writer, reader, keyed)                           \
  template <>                                                                          \
  const TopicDescriptor& TopicFor<::gw::Module::Type>() {                              \
    static const TopicDescriptor descriptor{topic, writer, reader, keyed,              \
                                            &Make<::gw::Module::Type##PubSubType>};    \
    return descriptor;                                                                 \
  }                                                                                    \
  template <>                                                                          \
  uint32_t SerializedSize<::gw::Module::Type>(const ::gw::Module::Type& sample) {      \
    static ::gw::Module::Type##PubSubType type; /* stateless for sizes */              \
    return type.getSerializedSizeProvider(const_cast<::gw::Module::Type*>(&sample))(); \
  }

GW_TOPIC(rl::v2, EpisodeChunk, "gw/rl/EpisodeChunk", "episode_chunk_writer", "episode_chunk_reader",
         false)
GW_TOPIC(rl::v2, PolicyWeights, "gw/rl/PolicyWeights", "policy_weights_writer",
         "policy_weights_reader", false)
GW_TOPIC(rl::v2, ActorStatus, "gw/rl/ActorStatus", "actor_status_writer", "actor_status_reader",
         true)
GW_TOPIC(rl::v2, ActorControl, "gw/rl/ActorControl", "actor_control_writer", "actor_control_reader",
         true)
GW_TOPIC(rl::v2, EvalResult, "gw/rl/EvalResult", "eval_result_writer", "eval_result_reader", false)
GW_TOPIC(rl::v2, TrainingStats, "gw/rl/TrainingStats", "training_stats_writer",
         "training_stats_reader", false)
GW_TOPIC(rl::v2, IngestGate, "gw/rl/IngestGate", "ingest_gate_writer", "ingest_gate_reader", false)
GW_TOPIC(tb::v2, FluoroFrame, "gw/tb/FluoroFrame", "fluoro_frame_writer", "fluoro_frame_reader",
         false)
GW_TOPIC(tb::v2, TrackingPoints, "gw/tb/TrackingPoints", "tracking_points_writer",
         "tracking_points_reader", false)
GW_TOPIC(tb::v2, ManipulatorCommand, "gw/tb/ManipulatorCommand",
         "manipulator_command_policy_writer", "manipulator_command_reader", false)
GW_TOPIC(tb::v2, ManipulatorState, "gw/tb/ManipulatorState", "manipulator_state_writer",
         "manipulator_state_reader", false)

#undef GW_TOPIC

}  // namespace gw::dds
