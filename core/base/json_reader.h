// A small JSON reader for the documents incal itself writes (report.json,
// certificate.json), many times faster than going through yaml-cpp: the
// history records one per calibration. Strict RFC 8259 syntax; numbers as
// doubles; duplicate keys keep the first.
#ifndef INCAL_JSON_READER_H_
#define INCAL_JSON_READER_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace incal {

struct JsonValue {
  enum class Type { kNull, kBoolean, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0;
  std::string text;
  std::vector<JsonValue> items;                            // kArray
  std::vector<std::pair<std::string, JsonValue>> members;  // kObject, in file order

  // The member named `key` of an object, or null (absent, or not an object).
  const JsonValue* Find(const std::string& key) const;
  // Find through a path of keys: At({"angles", "after", "fit"}).
  const JsonValue* At(std::initializer_list<const char*> keys) const;
  std::optional<double> Number() const { return type == Type::kNumber ? std::optional<double>(number) : std::nullopt; }
  std::string Text() const { return type == Type::kString ? text : ""; }
};

// Parses `text`; throws ConfigError naming `where` and the byte offset.
JsonValue ParseJson(const std::string& text, const std::string& where);

}  // namespace incal

#endif  // INCAL_JSON_READER_H_
