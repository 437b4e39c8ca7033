// Every topic's type support refuses a malformed payload by returning false (Fast DDS then drops
// the sample) instead of throwing out of DataReader::take: the generated deserialiser throws
// BadParamException for an encapsulation header whose first byte is not 0.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <memory>

#include "gw_rlPubSubTypes.h"
#include "idl/dds/topics.h"

namespace {

TEST(CheckedTypeSupport, MalformedEncapsulationIsRefusedNotThrown) {
  const std::unique_ptr<eprosima::fastdds::dds::TopicDataType> checked(
      gw::dds::TopicFor<gw::rl::v2::EpisodeChunk>().make_type_support());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(16);
  payload.length = 16;
  for (uint32_t i = 0; i < 16; ++i) payload.data[i] = 0xff;
  gw::rl::v2::EpisodeChunk chunk;
  bool ok = true;
  EXPECT_NO_THROW(ok = checked->deserialize(&payload, &chunk));
  EXPECT_FALSE(ok);
  // The generated type alone throws: the wrapper is what stands between a bad packet and the
  // process.
  gw::rl::v2::EpisodeChunkPubSubType generated;
  EXPECT_ANY_THROW(generated.deserialize(&payload, &chunk));
}

}  // namespace
