// The generated type support of a wire type, with a deserialiser that never throws.
//
// fastddsgen 2.3.0's deserialize() reads the encapsulation header outside its try block, so a
// sample whose first byte is not 0 throws eprosima::fastcdr::exception::BadParamException out
// of DataReader::take_next_sample: one malformed UDP packet from anyone who can reach the port
// ended the learner (episode_chunk_fuzz found it at once). Here any Fast CDR exception means
// "cannot be deserialised": deserialize() returns false, and Fast DDS drops the sample, logs
// it and goes on, as it does for every other undecodable sample.
#pragma once

#include <fastcdr/exceptions/Exception.h>

namespace gw::dds {

template <class Generated>
class CheckedTypeSupport : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace gw::dds
