#include "deploy/runtime/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "deploy/runtime/command_line.h"

namespace gw::deploy {

void InitLogging(std::string_view role, int id, std::string_view level) {
  const auto parsed = spdlog::level::from_str(std::string(level));
  // from_str maps anything unknown to "off": refuse instead of silencing a process.
  if (parsed == spdlog::level::off && level != "off") {
    throw UsageError("--log-level expects one of " + std::string(kLogLevels) + ", got '" +
                     std::string(level) + "'");
  }
  std::string tag(role);
  if (id >= 0) tag.append(":").append(std::to_string(id));  // append: GCC 12 -Wrestrict, PR 105651
  // spdlog patterns treat '%' as a flag: escape it in the role.
  std::string escaped;
  for (char c : tag) escaped += (c == '%') ? std::string("%%") : std::string(1, c);
  // Logs go to stderr, so stdout stays clean for data (--print-config, JSON benchmarks).
  spdlog::drop("gwnav");  // InitLogging may run twice (tests)
  auto logger = spdlog::stderr_color_mt("gwnav");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [" + escaped + "] [%l] %v");
  spdlog::set_level(parsed);
  spdlog::flush_on(spdlog::level::info);
}

}  // namespace gw::deploy
