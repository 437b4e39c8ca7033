// Fuzz target: the config loader (protobuf text, bounds, the schema's own checks) on every
// process's schema. A bad config must end in ConfigError naming the problem, never in a crash,
// another exception, or a hang.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "idl/config/actor_worker.pb.h"
#include "idl/config/config_loader.h"
#include "idl/config/learner.pb.h"
#include "idl/config/manipulator_agent.pb.h"
#include "idl/config/tracker.pb.h"
#include "idl/config/twin.pb.h"

namespace {

template <class Config>
void Parse(std::string_view text) {
  Config config;
  try {
    gw::config::ParseConfigText(text, "fuzz.pbtxt", &config);
  } catch (const gw::config::ConfigError&) {
    // Refused with a message: what a bad file must get.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Parse<gw::config::LearnerConfig>(text);
  Parse<gw::config::ActorWorkerConfig>(text);
  Parse<gw::config::TrackerConfig>(text);
  Parse<gw::config::ManipulatorAgentConfig>(text);
  Parse<gw::config::TwinConfig>(text);
  return 0;
}
