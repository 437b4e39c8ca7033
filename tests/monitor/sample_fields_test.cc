// Sample fields: every wire type has fields with distinct names, payloads are summarised, and
// a PolicyWeights' CRC is checked, so a damaged sample shows as damaged.
#include "deploy/monitor/sample_fields.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "deploy/monitor/topic_catalog.h"
#include "tests/support/wire_samples.h"

namespace m = gw::monitor;
namespace t = gw::testing;

namespace {

std::string Field(const m::Fields& fields, const std::string& name) {
  for (const auto& [n, v] : fields) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no field " << name;
  return {};
}

}  // namespace

TEST(SampleFields, EveryKnownTopicHasFieldsWithDistinctNames) {
  for (const m::TopicEntry& topic : m::KnownTopics()) {
    const auto names = topic.field_names();
    EXPECT_GE(names.size(), 5u) << topic.topic_name;
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size())
        << topic.topic_name;
  }
}

TEST(SampleFields, PolicyWeightsAreSummarisedAndTheirCrcChecked) {
  auto weights = t::MakePolicyWeights(3, 1000);
  m::Fields fields = m::FieldsOf(weights);
  EXPECT_EQ(Field(fields, "parameters"), "[1000 floats]");
  EXPECT_EQ(Field(fields, "parameters_bytes"), "4000");
  EXPECT_EQ(Field(fields, "crc_ok"), "true");
  EXPECT_EQ(Field(fields, "version"), std::to_string(weights.version()));
  weights.parameters()[17] += 1.0f;  // damaged on the way
  EXPECT_EQ(Field(m::FieldsOf(weights), "crc_ok"), "false");
}

TEST(SampleFields, BigSequencesAreCountedShortOnesShown) {
  const auto chunk = t::MakeEpisodeChunk(5, 12);
  const m::Fields fields = m::FieldsOf(chunk);
  EXPECT_EQ(Field(fields, "observation"),
            "[" + std::to_string(chunk.observation().size()) + " floats]");
  EXPECT_EQ(Field(fields, "num_steps"), "12");
  const auto frame = t::MakeFluoroFrame(1, 64, 48);
  EXPECT_EQ(Field(m::FieldsOf(frame), "pixels"),
            "[" + std::to_string(frame.pixels().size()) + " bytes]");
  gw::tb::v2::ManipulatorCommand command;
  command.rotation_rad_s(1.5f);
  command.mode(gw::tb::v2::COMMAND_ESTOP);
  EXPECT_EQ(Field(m::FieldsOf(command), "rotation_rad_s"), "1.5");
  EXPECT_EQ(Field(m::FieldsOf(command), "mode"), "ESTOP");
}

TEST(SampleFields, TopicsAreFoundByFullOrShortName) {
  ASSERT_NE(m::FindTopic("gw/tb/FluoroFrame"), nullptr);
  EXPECT_EQ(m::FindTopic("FluoroFrame"), m::FindTopic("gw/tb/FluoroFrame"));
  ASSERT_NE(m::FindTopic("BenchEpisodeChunk"), nullptr);
  EXPECT_EQ(m::FindTopic("BenchEpisodeChunk")->type_name, "gw::rl::v2::EpisodeChunk");
  EXPECT_EQ(m::FindTopic("Fluoro"), nullptr);
}
