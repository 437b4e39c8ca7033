// Loading process configurations from protobuf text format, with errors a person can act on.
//
// Every problem is reported as "<file>:<line>:<column>: <message>", all of them at once:
//   - syntax errors and unknown (e.g. misspelt) fields, from the protobuf parser: a misspelt
//     field is never silently ignored or defaulted;
//   - values outside the (gw.config.bounds) range declared in the .proto, checked for every
//     field including those absent from the file (proto3 reads them as 0), e.g.
//     "learner.pbtxt:12:3: replay.capacity must be > 0, got -5";
//   - cross-field rules a component adds through ConfigChecker::Expect.
// Lines and columns are 1-based; a field absent from the file is reported at "<file>" with
// "(not set in the file)" appended.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

namespace gw::config {

// All problems of one config, one "<file>:<line>:<col>: <message>" per line in what().
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// Collects problems with their file locations while a parsed config is checked.
class ConfigChecker {
 public:
  ConfigChecker(std::string source, const google::protobuf::Message& root,
                const google::protobuf::TextFormat::ParseInfoTree* locations);

  // Records "<where>: <field_path> <message>" unless ok, e.g.
  // Expect(n > 0, "replay.capacity", "must be > 0, got -5").
  void Expect(bool ok, std::string_view field_path, std::string_view message);
  // "<file>:<line>:<col>" of a field path such as "replay.capacity" or "actor.hidden_units[1]";
  // "<file>" if the field is not in the file.
  std::string Where(std::string_view field_path) const;

  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::string source_;
  const google::protobuf::Message& root_;
  const google::protobuf::TextFormat::ParseInfoTree* locations_;
  std::vector<std::string> problems_;
};

using ExtraChecks = std::function<void(ConfigChecker&)>;

// Checks every (gw.config.bounds) option in `message`, recursively.
void CheckBounds(const google::protobuf::Message& message, ConfigChecker& checker);

// Parses text-format `text` (named `source` in messages) into `out`, then checks bounds and
// `extra`. Throws ConfigError listing every problem; `out` is then unspecified.
void ParseConfigText(std::string_view text, const std::string& source,
                     google::protobuf::Message* out, const ExtraChecks& extra = {});
// Same for a file; a file that cannot be read is a ConfigError too.
void LoadConfigFile(const std::string& path, google::protobuf::Message* out,
                    const ExtraChecks& extra = {});

// The effective config in text format (for --print-config and run directories).
std::string ConfigToText(const google::protobuf::Message& message);

}  // namespace gw::config
