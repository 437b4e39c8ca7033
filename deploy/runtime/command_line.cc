#include "deploy/runtime/command_line.h"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdlib>
#include <map>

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

// CLI11 2.1 words a value given to a switch as "NAME was given a disallowed flag override".
constexpr std::string_view kFlagOverrideSuffix = " was given a disallowed flag override";

}  // namespace

struct CommandLine::Impl {
  struct Flag {
    CLI::Option* option = nullptr;
    std::string value_name;  // empty for a switch
    std::string default_value;
  };

  std::string program;
  std::string name;                 // the subcommand's name, "" for the program
  Impl* parent = nullptr;           // the program's Impl for a subcommand
  std::unique_ptr<CLI::App> owned;  // the program owns the CLI11 tree; subcommands point into it
  CLI::App* app = nullptr;
  std::map<std::string, Flag> flags;
  std::vector<std::unique_ptr<CommandLine>> subcommands;
  std::vector<std::string> positional;

  std::string Path() const { return name.empty() ? program : Concat(program, " ", name); }

  const Flag* FindHere(const std::string& flag) const {
    auto it = flags.find(flag);
    return it == flags.end() ? nullptr : &it->second;
  }
  // This command's flag, else the program's (subcommands accept the program's flags too).
  const Flag& Find(const std::string& flag) const {
    if (const Flag* found = FindHere(flag)) return *found;
    if (parent != nullptr) return parent->Find(flag);
    throw std::logic_error(Concat("flag --", flag, " was never declared"));
  }

  const CommandLine* Chosen() const {
    for (const auto& sub : subcommands)
      if (sub->impl_->app->parsed()) return sub.get();
    return nullptr;
  }

  std::string SubcommandNames() const {
    std::string names;
    for (const auto& sub : subcommands)
      names.append(names.empty() ? "" : ", ").append(sub->impl_->name);
    return names;
  }

  // "unknown flag --x", with the command that has it when it belongs to another one.
  std::string UnknownFlag(const std::string& arg, const Impl& given_to) const {
    const std::string flag = arg.substr(0, arg.find('='));
    std::string message = Concat("unknown flag ", flag);
    if (flag.rfind("--", 0) != 0) return message;
    const std::string bare = flag.substr(2);
    std::string owners;
    for (const auto& sub : subcommands) {
      if (&*sub->impl_ != &given_to && sub->impl_->FindHere(bare) != nullptr)
        owners.append(owners.empty() ? "" : ", ").append(sub->impl_->name);
    }
    if (!owners.empty()) message.append(Concat(" (a flag of '", program, " ", owners, "')"));
    return message;
  }

  // Mistakes CLI11 lets through because this class asks it to (extras allowed, values optional),
  // so that they can be reported in gwnav's words.
  void CheckParsed(const Impl& root) const {
    for (const std::string& extra : app->remaining()) {
      if (extra.size() > 1 && extra[0] == '-') throw UsageError(root.UnknownFlag(extra, *this));
      if (!subcommands.empty() && Chosen() == nullptr) {
        throw UsageError(
            Concat("unknown command '", extra, "' (expected ", SubcommandNames(), ")"));
      }
      throw UsageError(Concat("unexpected argument '", extra, "'"));
    }
    for (const auto& [flag, info] : flags) {
      // CLI11 records "--name" without a value, and "--name ''", as one empty value.
      if (!info.value_name.empty() && info.option->count() > 0 &&
          info.option->results().back().empty())
        throw UsageError(Concat("--", flag, " expects ", info.value_name));
    }
  }
};

CommandLine::CommandLine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

CommandLine::CommandLine(std::string program, std::string summary)
    : impl_(std::make_unique<Impl>()) {
  impl_->program = std::move(program);
  impl_->owned = std::make_unique<CLI::App>(std::move(summary), impl_->program);
  impl_->app = impl_->owned.get();
  impl_->app->allow_extras();
}

CommandLine::~CommandLine() = default;
CommandLine::CommandLine(CommandLine&&) noexcept = default;
CommandLine& CommandLine::operator=(CommandLine&&) noexcept = default;

void CommandLine::AddFlag(const std::string& name, const std::string& value_name,
                          const std::string& help, const std::string& default_value) {
  if (impl_->flags.count(name)) throw std::logic_error(Concat("flag --", name, " declared twice"));
  const std::string shown_value = value_name.empty() ? "VALUE" : value_name;
  const std::string described =
      default_value.empty() ? help : Concat(help, " (default: ", default_value, ")");
  // A missing value is accepted here and reported by CheckParsed as "--name expects VALUE":
  // CLI11's own words for it do not say what the value is. An empty value counts as missing
  // (it is nearly always an unset shell variable).
  CLI::Option* option = impl_->app->add_option(Concat("--", name), described);
  option->type_name(shown_value)
      ->expected(0, 1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  impl_->flags[name] = Impl::Flag{option, shown_value, default_value};
}

void CommandLine::AddSwitch(const std::string& name, const std::string& help) {
  if (impl_->flags.count(name)) throw std::logic_error(Concat("flag --", name, " declared twice"));
  CLI::Option* option = impl_->app->add_flag(Concat("--", name), help);
  option->disable_flag_override();
  impl_->flags[name] = Impl::Flag{option, "", ""};
}

void CommandLine::AllowPositional(const std::string& name, const std::string& help) {
  impl_->app->add_option(name, impl_->positional, help)->type_name("");
}

CommandLine& CommandLine::AddSubcommand(const std::string& name, const std::string& summary) {
  if (impl_->parent != nullptr)
    throw std::logic_error(Concat(impl_->Path(), ": subcommands do not nest"));
  auto impl = std::make_unique<Impl>();
  impl->program = impl_->program;
  impl->name = name;
  impl->parent = impl_.get();
  impl->app = impl_->app->add_subcommand(name, summary);
  impl->app->allow_extras()->fallthrough();
  impl->app->footer([parent = impl_.get()]() -> std::string {
    if (parent->flags.empty()) return "";
    return Concat("The flags of '", parent->program, "' apply too (", parent->program, " --help).");
  });
  impl_->app->require_subcommand(0, 1);
  impl_->subcommands.push_back(std::unique_ptr<CommandLine>(new CommandLine(std::move(impl))));
  return *impl_->subcommands.back();
}

bool CommandLine::Parse(int argc, const char* const* argv) {
  if (impl_->parent != nullptr)
    throw std::logic_error(Concat(impl_->Path(), ": parse the program's command line"));
  try {
    impl_->app->parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    return false;  // Usage() then describes the subcommand it came after, if any
  } catch (const CLI::ArgumentMismatch& e) {
    const std::string_view message = e.what();
    if (message.size() > kFlagOverrideSuffix.size() && message.ends_with(kFlagOverrideSuffix)) {
      throw UsageError(Concat("--", message.substr(0, message.size() - kFlagOverrideSuffix.size()),
                              " takes no value"));
    }
    throw UsageError(e.what());
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  impl_->CheckParsed(*impl_);
  const CommandLine* chosen = impl_->Chosen();
  if (chosen != nullptr) chosen->impl_->CheckParsed(*impl_);
  if (!impl_->subcommands.empty() && chosen == nullptr)
    throw UsageError(Concat("expected a command: ", impl_->SubcommandNames()));
  return true;
}

std::string CommandLine::subcommand() const {
  const CommandLine* chosen = impl_->Chosen();
  return chosen == nullptr ? "" : chosen->impl_->name;
}

const CommandLine& CommandLine::chosen() const {
  const CommandLine* chosen = impl_->Chosen();
  return chosen == nullptr ? *this : *chosen;
}

bool CommandLine::IsSet(const std::string& name) const {
  return impl_->Find(name).option->count() > 0;
}

std::string CommandLine::Get(const std::string& name) const {
  const Impl::Flag& flag = impl_->Find(name);
  const auto& results = flag.option->results();
  return results.empty() ? flag.default_value : results.back();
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

bool SplitCommaList(std::string_view text, std::vector<std::string>* out) {
  out->clear();
  if (text.find_first_not_of(" \t") == std::string_view::npos) return true;
  size_t start = 0;
  while (true) {
    const size_t comma = std::min(text.find(',', start), text.size());
    std::string_view entry = text.substr(start, comma - start);
    const size_t first = entry.find_first_not_of(" \t");
    if (first == std::string_view::npos) return false;
    entry = entry.substr(first, entry.find_last_not_of(" \t") - first + 1);
    out->emplace_back(entry);
    if (comma == text.size()) return true;
    start = comma + 1;
  }
}

std::vector<std::string> CommandLine::GetList(const std::string& name) const {
  const std::string text = Get(name);
  std::vector<std::string> items;
  if (!SplitCommaList(text, &items)) {
    throw UsageError(
        Concat("--", name, " expects A,B,... without empty entries, got '", text, "'"));
  }
  return items;
}

bool CommandLine::GetSwitch(const std::string& name) const {
  const Impl::Flag& flag = impl_->Find(name);
  if (!flag.value_name.empty()) throw std::logic_error(Concat("flag --", name, " is not a switch"));
  return flag.option->count() > 0;
}

const std::vector<std::string>& CommandLine::positional() const { return impl_->positional; }

std::string CommandLine::Usage() const {
  const CommandLine* about = impl_->Chosen();
  // CLI11 prefixes a subcommand's usage line with the name it is given: "gw-sim sweep".
  return about == nullptr ? impl_->app->help() : about->impl_->app->help(impl_->program);
}

const std::string& CommandLine::program() const { return impl_->program; }

}  // namespace gw::deploy
