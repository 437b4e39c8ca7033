// The task fingerprint: equal for equal task configs, different when any field differs, and
// the differences named field by field (what the learner logs about an actor of another task).
#include "idl/config/task_fingerprint.h"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"

namespace gw::config {
namespace {

TaskConfig DefaultTask() {
  TaskConfig task;
  const std::string file =
      std::string(std::getenv("GWNAV_SOURCE_DIR")) + "/deploy/config/actor_worker.pbtxt";
  gw::config::ActorWorkerConfig actor;
  LoadConfigFile(file, &actor);
  return actor.task();
}

TEST(TaskFingerprint, EqualConfigsHaveEqualFingerprints) {
  const TaskConfig a = DefaultTask();
  TaskConfig b;
  b.CopyFrom(a);
  EXPECT_EQ(TaskFingerprint(a), TaskFingerprint(b));
  EXPECT_EQ(TaskDifferences(a, b), "");
  // Text and back (as ActorStatus carries it) keeps the fingerprint.
  TaskConfig c;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(ConfigToText(a), &c));
  EXPECT_EQ(TaskFingerprint(a), TaskFingerprint(c));
}

TEST(TaskFingerprint, EveryDifferingFieldChangesItAndIsNamed) {
  const TaskConfig ours = DefaultTask();
  TaskConfig theirs = ours;
  theirs.set_success_radius_mm(ours.success_radius_mm() + 5);
  EXPECT_NE(TaskFingerprint(ours), TaskFingerprint(theirs));
  const std::string radius =
      "success_radius_mm: " + std::to_string(static_cast<int>(ours.success_radius_mm())) + " -> ";
  EXPECT_NE(TaskDifferences(ours, theirs).find(radius), std::string::npos)
      << TaskDifferences(ours, theirs);
  theirs.set_vessel("another_vessel");
  const std::string both = TaskDifferences(ours, theirs);
  EXPECT_NE(both.find("vessel: \"" + ours.vessel() + "\" -> \"another_vessel\""), std::string::npos)
      << both;
  EXPECT_NE(both.find("; "), std::string::npos) << "two fields, joined: " << both;
}

TEST(TaskFingerprint, IsShownAsSixteenHexDigits) {
  EXPECT_EQ(TaskFingerprintText(0x5eedull), "0000000000005eed");
}

}  // namespace
}  // namespace gw::config
