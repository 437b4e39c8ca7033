// deploy/pki.sh from a test: the script a user runs, on a folder of the test's own.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "tests/support/child_process.h"

namespace gw::testing {

// Runs `deploy/pki.sh ARGS` with its output in `log`; the script's exit code (-1 if it did not
// exit normally).
inline int RunPki(const std::string& args, const std::string& log) {
  const std::string command = SourceDir() + "/deploy/pki.sh " + args + " >" + log + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace gw::testing
