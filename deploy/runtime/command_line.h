// Command-line flags for gwnav executables: "--name value", "--name=value" and switches.
//
// Unknown flags, missing values and malformed numbers are UsageErrors naming the flag and what
// was expected ("--domain expects an integer in 0..232, got 'abc'"); mains print them with the
// usage text and exit with code 2. --help is always there.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gw::deploy {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  CommandLine(std::string program, std::string summary);

  // A flag with a value. An empty default means "not set" unless given.
  void AddFlag(const std::string& name, const std::string& value_name, const std::string& help,
               const std::string& default_value = "");
  // A boolean switch, false unless given.
  void AddSwitch(const std::string& name, const std::string& help);
  // Accept positional arguments (e.g. a sub-command), described in the usage text.
  void AllowPositional(const std::string& description);

  // Parses argv; returns false if --help was given (the caller prints Usage() and exits 0).
  bool Parse(int argc, const char* const* argv);

  bool IsSet(const std::string& name) const;
  std::string Get(const std::string& name) const;
  int64_t GetInt(const std::string& name, int64_t min, int64_t max) const;
  double GetDouble(const std::string& name) const;
  bool GetSwitch(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

  std::string Usage() const;
  const std::string& program() const { return program_; }

 private:
  struct Flag {
    std::string value_name;  // empty for a switch
    std::string help;
    std::string default_value;
    std::optional<std::string> value;
  };
  const Flag& Find(const std::string& name) const;

  std::string program_;
  std::string summary_;
  std::string positional_description_;
  std::map<std::string, Flag> flags_;
  std::vector<std::string> order_;
  std::vector<std::string> positional_;
};

}  // namespace gw::deploy
