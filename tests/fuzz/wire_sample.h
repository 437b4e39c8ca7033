// A wire sample from a fuzzer's bytes: the bytes a DataReader would hand to the type's CDR
// deserialiser, deserialised the same way (the generated PubSubType behind the
// CheckedTypeSupport every gwnav topic registers).
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <string_view>

#include "idl/dds/checked_type_support.h"

namespace gw::fuzz {

// True if `bytes` deserialise into *sample.
template <class PubSubType, class T>
bool Deserialize(std::string_view bytes, T* sample) {
  gw::dds::CheckedTypeSupport<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  return type.deserialize(&payload, sample);
}

// The bytes of `sample` as a writer would send them.
template <class PubSubType, class T>
std::string Serialize(T sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  type.serialize(&sample, &payload);
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

}  // namespace gw::fuzz
