// A small JSON reader for vessel files: values keep the line and column they started at, so
// a structural error (a radius <= 0, a missing field) can name its place in the file.
// Syntax errors throw JsonError("<source>:<line>:<col>: <what>"). Numbers are doubles.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace gw::sim {

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JsonMember;

struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<JsonValue> array;
  // In file order. A member type of its own, not std::pair: a pair of an incomplete type
  // inside its own definition is rejected by clang with libstdc++ (the fuzz build).
  std::vector<JsonMember> object;
  int line = 0, column = 0;

  const JsonValue* Find(const std::string& key) const;
  static const char* KindName(Kind kind);
};

struct JsonMember {
  std::string key;
  JsonValue value;
};

JsonValue ParseJson(const std::string& text, const std::string& source);

}  // namespace gw::sim
