// One log format for every gwnav process: "[time] [role:id] [level] message" (spdlog), so the
// logs of a whole cluster can be merged and read side by side.
#pragma once

#include <string>
#include <string_view>

namespace gw::deploy {

// Sets the default spdlog logger's pattern and level. id < 0 prints the role alone
// ("[learner]"); otherwise "[actor_worker:3]". Throws UsageError for an unknown level.
void InitLogging(std::string_view role, int id, std::string_view level);

// The accepted level names, for usage texts.
inline constexpr std::string_view kLogLevels = "trace|debug|info|warn|error|off";

}  // namespace gw::deploy
