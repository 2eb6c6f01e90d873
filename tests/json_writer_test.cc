// JsonWriter's strings: printable ASCII is written as it is (the fast path
// every key takes), anything else is escaped and made valid UTF-8 exactly as
// Quote does.
#include "incal/json_writer.h"

#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace incal
