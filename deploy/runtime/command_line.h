// Command-line flags and subcommands for gwnav executables, parsed by CLI11.
//
// Flags are "--name value", "--name=value" or switches; a program may have subcommands
// ("gw-sim sweep --push-mm 40"), each with flags of its own, after which the program's flags are
// still accepted. Help is generated ("--help", also after a subcommand).
//
// Every mistake is a UsageError naming the flag and what was expected ("unknown flag --domian",
// "--domain expects N", "--domain expects an integer in 0..232, got 'abc'", "--video takes no
// value", "unexpected argument 'x'", "unknown command 'swep' (expected run, sweep)"); mains print
// it with the usage text and exit with code 2 (see run_main.h). CLI11 stays behind this class,
// so its messages never reach a user untranslated and no other file depends on it.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gw::deploy {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "a, b ,c" -> {"a", "b", "c"}: split on commas, blanks around each entry dropped; "" -> {}.
// Returns false, with *out unspecified, when an entry is empty ("a,,b", "a,").
bool SplitCommaList(std::string_view text, std::vector<std::string>* out);

class CommandLine {
 public:
  CommandLine(std::string program, std::string summary);
  ~CommandLine();
  CommandLine(CommandLine&&) noexcept;
  CommandLine& operator=(CommandLine&&) noexcept;

  // A flag with a value. An empty default means "not set" unless given. Given twice, the last
  // one counts (scripts append overrides to a default command line).
  void AddFlag(const std::string& name, const std::string& value_name, const std::string& help,
               const std::string& default_value = "");
  // A boolean switch, false unless given.
  void AddSwitch(const std::string& name, const std::string& help);
  // Accept positional arguments, shown in the usage text as NAME... with their help.
  void AllowPositional(const std::string& name, const std::string& help);
  // A subcommand with its own flags and positionals. Once a program has subcommands, exactly one
  // must be given. The reference stays valid as long as this CommandLine.
  CommandLine& AddSubcommand(const std::string& name, const std::string& summary);

  // Parses argv (on the program's CommandLine, not a subcommand's); returns false if --help was
  // given (the caller prints Usage() and exits 0).
  bool Parse(int argc, const char* const* argv);

  // The subcommand given, "" for a program without subcommands.
  std::string subcommand() const;
  // The given subcommand's CommandLine, or *this without subcommands. Its getters also see the
  // program's flags.
  const CommandLine& chosen() const;

  // Getters look at this command's flags, then at the program's.
  bool IsSet(const std::string& name) const;
  std::string Get(const std::string& name) const;
  int64_t GetInt(const std::string& name, int64_t min, int64_t max) const;
  double GetDouble(const std::string& name) const;
  bool GetSwitch(const std::string& name) const;
  // A comma-separated flag (SplitCommaList); {} when it is empty, a UsageError for an empty entry.
  std::vector<std::string> GetList(const std::string& name) const;
  const std::vector<std::string>& positional() const;

  // Help for the command the user asked about: the subcommand's after "SUB --help".
  std::string Usage() const;
  // The program's name ("gw-sim"), also on a subcommand.
  const std::string& program() const;

 private:
  struct Impl;
  explicit CommandLine(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gw::deploy
