#include "deploy/monitor/dashboard/json_writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gw::monitor {

std::string JsonQuote(std::string_view value) {
  std::string out(1, '"');
  for (const char c : value) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

void JsonWriter::BeforeValue() {
  if (done_) throw std::logic_error("JSON: a value after the document's end");
  if (!scopes_.empty() && scopes_.back() == Scope::kObject) {
    if (!key_pending_) throw std::logic_error("JSON: a value in an object needs a key first");
    key_pending_ = false;
    return;
  }
  if (!first_in_scope_) text_ += ',';
  first_in_scope_ = false;
}

JsonWriter& JsonWriter::BeginObject() {
  BeforeValue();
  text_ += '{';
  scopes_.push_back(Scope::kObject);
  first_in_scope_ = true;
  return *this;
}

JsonWriter& JsonWriter::EndObject() {
  if (scopes_.empty() || scopes_.back() != Scope::kObject || key_pending_) {
    throw std::logic_error("JSON: EndObject without an open object (or after a bare key)");
  }
  text_ += '}';
  scopes_.pop_back();
  first_in_scope_ = false;
  done_ = scopes_.empty();
  return *this;
}

JsonWriter& JsonWriter::BeginArray() {
  BeforeValue();
  text_ += '[';
  scopes_.push_back(Scope::kArray);
  first_in_scope_ = true;
  return *this;
}

JsonWriter& JsonWriter::EndArray() {
  if (scopes_.empty() || scopes_.back() != Scope::kArray) {
    throw std::logic_error("JSON: EndArray without an open array");
  }
  text_ += ']';
  scopes_.pop_back();
  first_in_scope_ = false;
  done_ = scopes_.empty();
  return *this;
}

JsonWriter& JsonWriter::Key(std::string_view key) {
  if (scopes_.empty() || scopes_.back() != Scope::kObject || key_pending_) {
    throw std::logic_error("JSON: a key outside an object, or two keys in a row");
  }
  if (!first_in_scope_) text_ += ',';
  first_in_scope_ = false;
  text_ += JsonQuote(key);
  text_ += ':';
  key_pending_ = true;
  return *this;
}

JsonWriter& JsonWriter::String(std::string_view value) {
  BeforeValue();
  text_ += JsonQuote(value);
  done_ = scopes_.empty();
  return *this;
}

JsonWriter& JsonWriter::Number(double value) {
  BeforeValue();
  if (!std::isfinite(value)) {
    text_ += "null";
  } else {
    char number[32];
    std::snprintf(number, sizeof number, "%.9g", value);
    text_ += number;
  }
  done_ = scopes_.empty();
  return *this;
}

JsonWriter& JsonWriter::Integer(int64_t value) {
  BeforeValue();
  text_ += std::to_string(value);
  done_ = scopes_.empty();
  return *this;
}

JsonWriter& JsonWriter::Bool(bool value) {
  BeforeValue();
  text_ += value ? "true" : "false";
  done_ = scopes_.empty();
  return *this;
}

JsonWriter& JsonWriter::Null() {
  BeforeValue();
  text_ += "null";
  done_ = scopes_.empty();
  return *this;
}

const std::string& JsonWriter::text() const {
  if (!scopes_.empty()) throw std::logic_error("JSON: the document has an open object or array");
  return text_;
}

}  // namespace gw::monitor
