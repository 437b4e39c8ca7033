// A minimal streaming JSON writer for the dashboard's API: objects, arrays, strings (escaped per
// RFC 8259), numbers (a non-finite number is written as null, which JSON has instead of NaN)
// and booleans. Commas and nesting are tracked; misuse (a value where a key is due, an
// unbalanced End) throws std::logic_error, so a malformed document cannot be produced quietly.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gw::monitor {

class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(std::string_view key);
  JsonWriter& String(std::string_view value);
  JsonWriter& Number(double value);
  JsonWriter& Integer(int64_t value);
  JsonWriter& Bool(bool value);
  JsonWriter& Null();

  // The document; throws std::logic_error while an object or array is open.
  const std::string& text() const;

 private:
  enum class Scope { kObject, kArray };
  void BeforeValue();
  std::string text_;
  std::vector<Scope> scopes_;
  bool first_in_scope_ = true;
  bool key_pending_ = false;
  bool done_ = false;
};

// `value` as a JSON string literal, quotes included.
std::string JsonQuote(std::string_view value);

}  // namespace gw::monitor
