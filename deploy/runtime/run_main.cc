#include "deploy/runtime/run_main.h"

#include <exception>
#include <iostream>

#include "idl/config/config_loader.h"

namespace gw::deploy {

int RunMain(CommandLine& cli, int argc, char** argv, const std::function<int()>& body) {
  try {
    if (!cli.Parse(argc, argv)) {
      std::cout << cli.Usage();
      return kExitOk;
    }
    return body();
  } catch (const UsageError& e) {
    std::cerr << cli.program() << ": " << e.what() << "\n\n" << cli.Usage();
    return kExitUsageError;
  } catch (const InputError& e) {
    std::cerr << cli.program() << ": " << e.what() << "\n";
    return kExitUsageError;
  } catch (const gw::config::ConfigError& e) {
    for (const std::string& problem : e.problems())
      std::cerr << cli.program() << ": " << problem << "\n";
    return kExitUsageError;
  } catch (const std::exception& e) {
    std::cerr << cli.program() << ": " << e.what() << "\n";
    return kExitRuntimeError;
  }
}

}  // namespace gw::deploy
