// RunMain: what every gwnav executable's main() does around its own work, so all of them parse,
// fail and exit alike:
//
//   exit 0  done (also after --help, which prints the usage text to stdout)
//   exit 1  runtime error: the work could not be done (a file, DDS, a simulation)
//   exit 2  usage, configuration or input error: a bad flag, a bad config file, an input file
//           the program cannot take (an InputError)
//
// Errors go to stderr, each line "PROGRAM: message": a UsageError followed by the usage text, a
// ConfigError one line per problem ("gw-learner: file:line:col: replay.capacity must be > 0,
// got -5"), an InputError or anything else its message.
#pragma once

#include <functional>
#include <stdexcept>

#include "deploy/runtime/command_line.h"

namespace gw::deploy {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeError = 1;
inline constexpr int kExitUsageError = 2;

// Input the user gave that the program cannot take (an empty frame folder, a corrupt image):
// exit 2 like a bad flag, without the usage text.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses argv into `cli` and runs `body` (which reads `cli` and returns the exit code),
// mapping what either throws to the exit codes above.
int RunMain(CommandLine& cli, int argc, char** argv, const std::function<int()>& body);

}  // namespace gw::deploy
