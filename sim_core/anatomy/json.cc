#include "sim_core/anatomy/json.h"

#include <cstdlib>

namespace gw::sim {
namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  JsonValue ParseDocument() {
    JsonValue v = ParseValue(0);
    SkipSpace();
    if (pos_ < text_.size()) Fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw JsonError(source_ + ":" + std::to_string(line_) + ":" + std::to_string(column_) + ": " +
                    what);
  }

  void Advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++pos_;
  }

  void SkipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r')) {
      Advance();
    }
  }

  void Expect(char c) {
    SkipSpace();
    if (pos_ >= text_.size() || text_[pos_] != c) Fail(std::string("expected '") + c + "'");
    Advance();
  }

  JsonValue ParseValue(int depth) {
    if (depth > 64) Fail("nesting deeper than 64 levels");
    SkipSpace();
    if (pos_ >= text_.size()) Fail("unexpected end of file");
    JsonValue v;
    v.line = line_;
    v.column = column_;
    const char c = text_[pos_];
    if (c == '{') {
      v.kind = JsonValue::Kind::kObject;
      Advance();
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == '}') {
        Advance();
        return v;
      }
      while (true) {
        SkipSpace();
        if (pos_ >= text_.size() || text_[pos_] != '"') Fail("expected a string key");
        std::string key = ParseString();
        Expect(':');
        v.object.push_back(JsonMember{std::move(key), ParseValue(depth + 1)});
        SkipSpace();
        if (pos_ < text_.size() && text_[pos_] == ',') {
          Advance();
          continue;
        }
        Expect('}');
        return v;
      }
    }
    if (c == '[') {
      v.kind = JsonValue::Kind::kArray;
      Advance();
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == ']') {
        Advance();
        return v;
      }
      while (true) {
        v.array.push_back(ParseValue(depth + 1));
        SkipSpace();
        if (pos_ < text_.size() && text_[pos_] == ',') {
          Advance();
          continue;
        }
        Expect(']');
        return v;
      }
    }
    if (c == '"') {
      v.kind = JsonValue::Kind::kString;
      v.string = ParseString();
      return v;
    }
    if (Literal("true")) {
      v.kind = JsonValue::Kind::kBool;
      v.boolean = true;
      return v;
    }
    if (Literal("false")) {
      v.kind = JsonValue::Kind::kBool;
      return v;
    }
    if (Literal("null")) return v;
    if (c == '-' || (c >= '0' && c <= '9')) {
      v.kind = JsonValue::Kind::kNumber;
      const char* begin = text_.c_str() + pos_;
      char* end = nullptr;
      v.number = std::strtod(begin, &end);
      if (end == begin) Fail("malformed number");
      for (const char* p = begin; p < end; ++p) Advance();
      return v;
    }
    Fail(std::string("unexpected character '") + c + "'");
  }

  bool Literal(const char* word) {
    const std::string w(word);
    if (text_.compare(pos_, w.size(), w) != 0) return false;
    for (size_t i = 0; i < w.size(); ++i) Advance();
    return true;
  }

  std::string ParseString() {
    Advance();  // opening quote
    std::string out;
    while (true) {
      if (pos_ >= text_.size()) Fail("unterminated string");
      const char c = text_[pos_];
      if (c == '"') {
        Advance();
        return out;
      }
      if (c == '\n') Fail("newline inside a string");
      if (c == '\\') {
        Advance();
        if (pos_ >= text_.size()) Fail("unterminated string");
        const char e = text_[pos_];
        switch (e) {
          case '"':
            out += '"';
            break;
          case '\\':
            out += '\\';
            break;
          case '/':
            out += '/';
            break;
          case 'n':
            out += '\n';
            break;
          case 't':
            out += '\t';
            break;
          case 'r':
            out += '\r';
            break;
          case 'b':
            out += '\b';
            break;
          case 'f':
            out += '\f';
            break;
          default:
            Fail(std::string("unsupported escape '\\") + e + "'");
        }
        Advance();
        continue;
      }
      out += c;
      Advance();
    }
  }

  const std::string& text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 1, column_ = 1;
};

}  // namespace

const JsonValue* JsonValue::Find(const std::string& key) const {
  for (const auto& [k, v] : object) {
    if (k == key) return &v;
  }
  return nullptr;
}

const char* JsonValue::KindName(Kind kind) {
  switch (kind) {
    case Kind::kNull:
      return "null";
    case Kind::kBool:
      return "a boolean";
    case Kind::kNumber:
      return "a number";
    case Kind::kString:
      return "a string";
    case Kind::kArray:
      return "an array";
    case Kind::kObject:
      return "an object";
  }
  return "?";
}

JsonValue ParseJson(const std::string& text, const std::string& source) {
  return Parser(text, source).ParseDocument();
}

}  // namespace gw::sim
