#include "deploy/runtime/command_line.h"

#include <charconv>
#include <cstdlib>
#include <sstream>

namespace gw::deploy {
namespace {

// Messages are built by append: GCC 12 warns falsely (-Wrestrict, PR 105651) on
// "literal" + std::string chains.
template <class... Parts>
std::string Concat(const Parts&... parts) {
  std::string out;
  (out.append(parts), ...);
  return out;
}

}  // namespace

CommandLine::CommandLine(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void CommandLine::AddFlag(const std::string& name, const std::string& value_name,
                          const std::string& help, const std::string& default_value) {
  if (!flags_.count(name)) order_.push_back(name);
  flags_[name] = Flag{value_name.empty() ? "VALUE" : value_name, help, default_value, {}};
}

void CommandLine::AddSwitch(const std::string& name, const std::string& help) {
  if (!flags_.count(name)) order_.push_back(name);
  flags_[name] = Flag{"", help, "", {}};
}

void CommandLine::AllowPositional(const std::string& description) {
  positional_description_ = description;
}

bool CommandLine::Parse(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return false;
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      if (positional_description_.empty()) {
        throw UsageError(Concat("unexpected argument '", arg, "'"));
      }
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    auto it = flags_.find(name);
    if (it == flags_.end()) throw UsageError(Concat("unknown flag --", name));
    Flag& flag = it->second;
    if (flag.value_name.empty()) {
      if (inline_value) throw UsageError(Concat("--", name, " takes no value"));
      flag.value.emplace(1, '1');  // a switch that is set
      continue;
    }
    if (inline_value) {
      flag.value = *inline_value;
    } else {
      if (i + 1 >= argc) throw UsageError(Concat("--", name, " expects ", flag.value_name));
      flag.value = argv[++i];
    }
  }
  return true;
}

const CommandLine::Flag& CommandLine::Find(const std::string& name) const {
  auto it = flags_.find(name);
  if (it == flags_.end()) throw std::logic_error(Concat("flag --", name, " was never declared"));
  return it->second;
}

bool CommandLine::IsSet(const std::string& name) const { return Find(name).value.has_value(); }

std::string CommandLine::Get(const std::string& name) const {
  const Flag& flag = Find(name);
  return flag.value.value_or(flag.default_value);
}

int64_t CommandLine::GetInt(const std::string& name, int64_t min, int64_t max) const {
  const std::string text = Get(name);
  int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < min ||
      value > max) {
    throw UsageError(Concat("--", name, " expects an integer in ", std::to_string(min), "..",
                            std::to_string(max), ", got '", text, "'"));
  }
  return value;
}

double CommandLine::GetDouble(const std::string& name) const {
  const std::string text = Get(name);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw UsageError(Concat("--", name, " expects a number, got '", text, "'"));
  }
  return value;
}

bool CommandLine::GetSwitch(const std::string& name) const { return IsSet(name); }

std::string CommandLine::Usage() const {
  std::ostringstream out;
  out << "Usage: " << program_ << " [flags]";
  if (!positional_description_.empty()) out << " " << positional_description_;
  out << "\n\n" << summary_ << "\n\nFlags:\n";
  for (const auto& name : order_) {
    const Flag& flag = flags_.at(name);
    std::string left = "  --" + name + (flag.value_name.empty() ? "" : " " + flag.value_name);
    if (left.size() < 30) left.resize(30, ' ');
    out << left << " " << flag.help;
    if (!flag.default_value.empty()) out << " (default: " << flag.default_value << ")";
    out << "\n";
  }
  out << "  --help                         this text\n";
  return out.str();
}

}  // namespace gw::deploy
