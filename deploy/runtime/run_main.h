// RunMain: what every gwnav executable's main() does around its own work, so all of them parse,
// fail and exit alike:
//
//   exit 0  done (also after --help, which prints the usage text to stdout)
//   exit 1  runtime error: the work could not be done (a file, DDS, a simulation)
//   exit 2  usage or configuration error: a bad flag, a bad config file
//
// Errors go to stderr, each line "PROGRAM: message": a UsageError followed by the usage text, a
// ConfigError one line per problem ("gw-learner: file:line:col: replay.capacity must be > 0,
// got -5"), anything else its message.
#pragma once

#include <functional>

#include "deploy/runtime/command_line.h"

namespace gw::deploy {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeError = 1;
inline constexpr int kExitUsageError = 2;

// Parses argv into `cli` and runs `body` (which reads `cli` and returns the exit code),
// mapping what either throws to the exit codes above.
int RunMain(CommandLine& cli, int argc, char** argv, const std::function<int()>& body);

}  // namespace gw::deploy
