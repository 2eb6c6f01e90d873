// JsonWriter's strings: printable ASCII is written as it is (the fast path
// every key takes), anything else is escaped and made valid UTF-8 exactly as
// Quote does.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/json_writer.h"

namespace incal {
namespace {

std::string KeyAndValue(const std::string& key, const std::string& value) {
  JsonWriter j;
  j.BeginObject().Key(key).Value(value);
  if (key.find('\0') == std::string::npos) j.Key(key.c_str()).Value(value.c_str());  // a C string ends at NUL
  else j.Key(key).Value(value);
  j.EndObject();
  return j.str();
}

TEST(JsonWriter, StringsAreQuotedAndEscapedOnEveryPath) {
  const std::string texts[] = {"",        "plain",      "with space",  "quote\"inside", "back\\slash",
                               "new\nline", "tab\tand\rcr", std::string("nul\0byte", 8), "\x01\x1f",
                               "del\x7f",  "caf\xc3\xa9", "bad\xff" "byte", "~!@#$%^&*()_+{}|:<>?"};
  for (const std::string& t : texts) {
    const std::string q = JsonWriter::Quote(t);
    EXPECT_EQ(KeyAndValue(t, t), "{\n  " + q + ": " + q + ",\n  " + q + ": " + q + "\n}\n") << q;
  }
  EXPECT_EQ(JsonWriter::Quote("plain"), "\"plain\"");
  EXPECT_EQ(JsonWriter::Quote("quote\"back\\"), "\"quote\\\"back\\\\\"");
  EXPECT_EQ(JsonWriter::Quote("a\nb\tc\x01"), "\"a\\nb\\tc\\u0001\"");
  EXPECT_EQ(JsonWriter::Quote("del\x7f"), "\"del\x7f\"");  // valid JSON as it is
  EXPECT_EQ(JsonWriter::Quote("caf\xc3\xa9"), "\"caf\xc3\xa9\"");
  EXPECT_EQ(JsonWriter::Quote("bad\xff"), "\"bad\xef\xbf\xbd\"");  // U+FFFD for the invalid byte
}

// Sink mode hands over the same document as events: numbers as the doubles
// themselves (text would print 12 digits), non-finite ones as null, strings
// as valid UTF-8.
class RecordingSink : public JsonSink {
 public:
  void BeginObject() override { events.push_back("{"); }
  void EndObject() override { events.push_back("}"); }
  void BeginArray() override { events.push_back("["); }
  void EndArray() override { events.push_back("]"); }
  void Key(std::string_view k) override { events.push_back("key " + std::string(k)); }
  void Number(double v) override { numbers.push_back(v), events.push_back("number"); }
  void Integer(long v) override { events.push_back("int " + std::to_string(v)); }
  void Boolean(bool v) override { events.push_back(v ? "true" : "false"); }
  void Text(const std::string& t) override { events.push_back("text " + t); }
  void Null() override { events.push_back("null"); }
  std::vector<std::string> events;
  std::vector<double> numbers;
};

TEST(JsonWriter, SinkModeHandsOverTheDocumentWithExactNumbers) {
  RecordingSink sink;
  const double third = 1.0 / 3.0;
  {
    JsonWriter j(&sink);
    j.BeginObject().Key("x").Value(third).Key("n").Value(NAN).Key("list").BeginArray().Value(7).Value(true);
    j.Value("bad\xff").Null().EndArray().EndObject();
    EXPECT_EQ(j.str(), "");
  }
  const std::vector<std::string> expected = {"{", "key x", "number", "key n", "null", "key list", "[", "int 7",
                                             "true", "text bad\xef\xbf\xbd", "null", "]", "}"};
  EXPECT_EQ(sink.events, expected);
  ASSERT_EQ(sink.numbers.size(), 1u);
  EXPECT_EQ(sink.numbers[0], third);  // not 0.333333333333
}

}  // namespace
}  // namespace incal
