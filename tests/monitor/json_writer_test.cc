// JsonWriter: escaping per RFC 8259, nesting and commas, NaN as null, misuse refused.
#include "deploy/monitor/dashboard/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using gw::monitor::JsonQuote;
using gw::monitor::JsonWriter;

TEST(JsonWriter, WritesNestedObjectsAndArraysWithCommas) {
  JsonWriter json;
  json.BeginObject();
  json.Key("a").Integer(1);
  json.Key("b").BeginArray().Number(0.5).Bool(true).Null().String("x").EndArray();
  json.Key("c").BeginObject().Key("d").BeginArray().EndArray().EndObject();
  json.EndObject();
  EXPECT_EQ(json.text(), R"({"a":1,"b":[0.5,true,null,"x"],"c":{"d":[]}})");
}

TEST(JsonWriter, EscapesWhatJsonRequires) {
  EXPECT_EQ(JsonQuote("a\"b\\c\nd\te"), R"("a\"b\\c\nd\te")");
  EXPECT_EQ(JsonQuote(std::string("\x01", 1)), R"("\u0001")");
  EXPECT_EQ(JsonQuote("vena_hepatica_dextra"), R"("vena_hepatica_dextra")");
}

TEST(JsonWriter, ANumberThatIsNotFiniteIsNull) {
  JsonWriter json;
  json.BeginArray().Number(NAN).Number(INFINITY).Number(-2.25).EndArray();
  EXPECT_EQ(json.text(), "[null,null,-2.25]");
}

TEST(JsonWriter, MisuseThrowsInsteadOfWritingBadJson) {
  JsonWriter value_without_key;
  value_without_key.BeginObject();
  EXPECT_THROW(value_without_key.Integer(1), std::logic_error);
  JsonWriter unbalanced;
  unbalanced.BeginArray();
  EXPECT_THROW(unbalanced.EndObject(), std::logic_error);
  EXPECT_THROW(unbalanced.text(), std::logic_error);
  JsonWriter key_in_array;
  key_in_array.BeginArray();
  EXPECT_THROW(key_in_array.Key("k"), std::logic_error);
}
