#include "idl/config/config_loader.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "idl/config/bounds.pb.h"

namespace gw::config {

namespace pb = google::protobuf;

namespace {

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += (out.empty() ? "" : "\n") + line;
  return out;
}

class CollectErrors : public pb::io::ErrorCollector {
 public:
  explicit CollectErrors(const std::string& source) : source_(source) {}
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    problems.push_back(source_ + ":" + std::to_string(line + 1) + ":" +
                       std::to_string(column + 1) + ": " + message);
  }
  std::vector<std::string> problems;

 private:
  const std::string& source_;
};

std::string FormatNumber(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// "must be > 0 and <= 1" from the declared bounds.
std::string DescribeRange(const Bounds& b) {
  std::vector<std::string> parts;
  if (b.has_gt()) parts.push_back("> " + FormatNumber(b.gt()));
  if (b.has_ge()) parts.push_back(">= " + FormatNumber(b.ge()));
  if (b.has_lt()) parts.push_back("< " + FormatNumber(b.lt()));
  if (b.has_le()) parts.push_back("<= " + FormatNumber(b.le()));
  std::string out = "must be";
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? " and " : " ") + parts[i];
  return out;
}

bool InRange(const Bounds& b, double v) {
  if (std::isnan(v)) return false;
  return (!b.has_gt() || v > b.gt()) && (!b.has_ge() || v >= b.ge()) &&
         (!b.has_lt() || v < b.lt()) && (!b.has_le() || v <= b.le());
}

bool HasRange(const Bounds& b) { return b.has_gt() || b.has_ge() || b.has_lt() || b.has_le(); }

// Numeric value of element `index` (-1: singular) of a scalar field, as double for the check
// and as text for the message.
bool NumericValue(const pb::Message& m, const pb::FieldDescriptor* f, int index, double* value,
                  std::string* text) {
  const pb::Reflection* r = m.GetReflection();
  const bool rep = index >= 0;
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32: {
      const auto v = rep ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f);
      *value = v, *text = std::to_string(v);
      return true;
    }
    case pb::FieldDescriptor::CPPTYPE_INT64: {
      const auto v = rep ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f);
      *value = static_cast<double>(v), *text = std::to_string(v);
      return true;
    }
    case pb::FieldDescriptor::CPPTYPE_UINT32: {
      const auto v = rep ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f);
      *value = v, *text = std::to_string(v);
      return true;
    }
    case pb::FieldDescriptor::CPPTYPE_UINT64: {
      const auto v = rep ? r->GetRepeatedUInt64(m, f, index) : r->GetUInt64(m, f);
      *value = static_cast<double>(v), *text = std::to_string(v);
      return true;
    }
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: {
      *value = rep ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f);
      *text = FormatNumber(*value);
      return true;
    }
    case pb::FieldDescriptor::CPPTYPE_FLOAT: {
      *value = rep ? r->GetRepeatedFloat(m, f, index) : r->GetFloat(m, f);
      *text = FormatNumber(*value);
      return true;
    }
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      const auto* e = rep ? r->GetRepeatedEnum(m, f, index) : r->GetEnum(m, f);
      *value = e->number(), *text = e->name();
      return true;
    }
    default:
      return false;
  }
}

std::string EnumChoices(const pb::FieldDescriptor* f, const Bounds& b) {
  std::string out;
  const pb::EnumDescriptor* e = f->enum_type();
  for (int i = 0; i < e->value_count(); ++i) {
    if (!InRange(b, e->value(i)->number())) continue;
    out += (out.empty() ? "" : ", ") + e->value(i)->name();
  }
  return out;
}

void CheckBoundsAt(const pb::Message& m, const std::string& prefix, ConfigChecker& checker) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    const std::string path = prefix + f->name();
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      // Absent sub-messages are checked too: their defaults must satisfy the bounds.
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(m, f); ++k) {
          CheckBoundsAt(r->GetRepeatedMessage(m, f, k), path + "[" + std::to_string(k) + "].",
                        checker);
        }
      } else {
        CheckBoundsAt(r->GetMessage(m, f), path + ".", checker);
      }
      continue;
    }
    if (!f->options().HasExtension(bounds)) continue;
    const Bounds& b = f->options().GetExtension(bounds);
    if (b.non_empty()) {
      const bool empty = f->is_repeated() ? r->FieldSize(m, f) == 0
                         : f->cpp_type() == pb::FieldDescriptor::CPPTYPE_STRING
                             ? r->GetString(m, f).empty()
                             : false;
      checker.Expect(!empty, path, "must not be empty");
    }
    if (!HasRange(b)) continue;
    const int count = f->is_repeated() ? r->FieldSize(m, f) : 1;
    for (int k = 0; k < count; ++k) {
      const int index = f->is_repeated() ? k : -1;
      double value = 0;
      std::string text;
      if (!NumericValue(m, f, index, &value, &text)) continue;
      if (InRange(b, value)) continue;
      const std::string element = f->is_repeated() ? path + "[" + std::to_string(k) + "]" : path;
      if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_ENUM) {
        checker.Expect(false, element, "must be one of " + EnumChoices(f, b) + ", got " + text);
      } else {
        checker.Expect(false, element, DescribeRange(b) + ", got " + text);
      }
    }
  }
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error(JoinLines(problems)), problems_(std::move(problems)) {}

ConfigChecker::ConfigChecker(std::string source, const pb::Message& root,
                             const pb::TextFormat::ParseInfoTree* locations)
    : source_(std::move(source)), root_(root), locations_(locations) {}

void ConfigChecker::Expect(bool ok, std::string_view field_path, std::string_view message) {
  if (ok) return;
  const std::string where = Where(field_path);
  // A field absent from the file reads as 0 / empty in proto3: say so, it is the likely cause.
  const char* hint = where == source_ ? " (not set in the file)" : "";
  problems_.push_back(where + ": " + std::string(field_path) + " " + std::string(message) + hint);
}

std::string ConfigChecker::Where(std::string_view field_path) const {
  const pb::Descriptor* d = root_.GetDescriptor();
  const pb::TextFormat::ParseInfoTree* tree = locations_;
  pb::TextFormat::ParseLocation location;
  std::string_view rest = field_path;
  while (tree && d && !rest.empty()) {
    const size_t dot = rest.find('.');
    std::string_view part = rest.substr(0, dot);
    rest = dot == std::string_view::npos ? std::string_view{} : rest.substr(dot + 1);
    int index = -1;
    if (const size_t bracket = part.find('['); bracket != std::string_view::npos) {
      index = std::stoi(std::string(part.substr(bracket + 1)));
      part = part.substr(0, bracket);
    }
    const pb::FieldDescriptor* f = d->FindFieldByName(std::string(part));
    if (!f) break;
    if (f->is_repeated() && index < 0) index = 0;
    location = tree->GetLocation(f, index);
    // List syntax ("[1, 2, 3]") records one location for the whole list.
    if (location.line < 0 && index > 0) location = tree->GetLocation(f, 0);
    if (location.line < 0) break;
    if (rest.empty()) {
      return source_ + ":" + std::to_string(location.line + 1) + ":" +
             std::to_string(location.column + 1);
    }
    tree = tree->GetTreeForNested(f, index);
    d = f->message_type();
  }
  return source_;
}

void CheckBounds(const pb::Message& message, ConfigChecker& checker) {
  CheckBoundsAt(message, "", checker);
}

void ParseConfigText(std::string_view text, const std::string& source, pb::Message* out,
                     const ExtraChecks& extra) {
  CollectErrors errors(source);
  pb::TextFormat::ParseInfoTree locations;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&locations);
  out->Clear();
  if (!parser.ParseFromString(std::string(text), out)) {
    if (errors.problems.empty()) errors.problems.push_back(source + ": could not be parsed");
    throw ConfigError(std::move(errors.problems));
  }
  ConfigChecker checker(source, *out, &locations);
  CheckBounds(*out, checker);
  if (extra) extra(checker);
  if (!checker.problems().empty()) throw ConfigError(checker.problems());
}

void LoadConfigFile(const std::string& path, pb::Message* out, const ExtraChecks& extra) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ConfigError({path + ": cannot open config file"});
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw ConfigError({path + ": read error"});
  ParseConfigText(text.str(), path, out, extra);
}

std::string ConfigToText(const pb::Message& message) {
  std::string out;
  pb::TextFormat::Printer printer;
  printer.PrintToString(message, &out);
  return out;
}

}  // namespace gw::config
