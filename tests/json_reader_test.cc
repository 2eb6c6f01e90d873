// The JSON reader (base/json_reader.h) against the writer.
#include <string>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "base/json_reader.h"
#include "base/json_writer.h"

namespace incal {
namespace {

// The reader takes back what the writer writes, and refuses what is not JSON.
TEST(JsonReader, ReadsWhatTheWriterWritesAndRefusesTheRest) {
  JsonWriter j;
  j.BeginObject().Key("a").Value(1.5).Key("s").Value(std::string("x \"q\" \\ \n é")).Key("n").Null();
  j.Key("list").BeginArray().Value(true).Value(-2L).ExactValue(0.1).EndArray().EndObject();
  const JsonValue v = ParseJson(j.str(), "doc");
  EXPECT_EQ(v.Find("a")->number, 1.5);
  EXPECT_EQ(v.Find("s")->text, "x \"q\" \\ \n é");
  EXPECT_EQ(v.Find("n")->type, JsonValue::Type::kNull);
  EXPECT_TRUE(v.At({"list"})->items[0].boolean);
  EXPECT_EQ(v.At({"list"})->items[1].number, -2.0);
  EXPECT_EQ(v.At({"list"})->items[2].number, 0.1);  // 17 digits: the very double
  EXPECT_EQ(v.At({"a", "b"}), nullptr);
  EXPECT_EQ(ParseJson("\"\\u00e9\"", "doc").text, "é");
  for (const char* bad : {"", "{", "{\"a\" 1}", "[1,]", "tru", "{\"a\": 1} x", "\"open", "[.5]"}) {
    try {
      ParseJson(bad, "doc.json");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("doc.json: byte ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace incal
