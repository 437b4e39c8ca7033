// A default config with one line changed, for a test that runs a process on it: the installed
// deploy/config/NAME.pbtxt (deploy::DefaultConfigPath) with the first `from` replaced by `to`,
// written to `path`. Throws std::runtime_error if `from` is not in it, so a test cannot go on
// with a config it did not mean.
#pragma once

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "deploy/runtime/process_config.h"

namespace gw::testing {

inline void WriteDefaultConfigWith(const std::string& name, const std::string& from,
                                   const std::string& to, const std::string& path) {
  std::ifstream in(gw::deploy::DefaultConfigPath(name));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find(from);
  if (at == std::string::npos)
    throw std::runtime_error("'" + from + "' is not in the default " + name + " config");
  text.replace(at, from.size(), to);
  std::ofstream(path) << text;
}

}  // namespace gw::testing
