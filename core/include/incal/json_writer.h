// A minimal streaming JSON writer (objects, arrays, numbers, strings).
// Non-finite numbers are written as null: JSON has no NaN. In tree mode it
// builds the same document as values instead of text, numbers as the
// doubles themselves (for the Python module: numbers never cross as text).
#ifndef INCAL_JSON_WRITER_H_
#define INCAL_JSON_WRITER_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace incal {

// One JSON value; a document is a tree of them.
struct JsonValue {
  enum Kind { kNull, kBool, kInt, kDouble, kString, kArray, kObject } kind = kNull;
  bool boolean = false;
  long integer = 0;
  double number = 0;
  std::string text;                                          // kString (valid UTF-8)
  std::vector<JsonValue> items;                              // kArray
  std::vector<std::pair<std::string, JsonValue>> members;    // kObject, in order
};

class JsonWriter {
 public:
  JsonWriter() = default;
  // Tree mode: the document goes into *tree (which must outlive the writer);
  // str() stays empty.
  explicit JsonWriter(JsonValue* tree) : tree_(tree) {}

  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(std::string_view k);
  JsonWriter& Value(double v);
  JsonWriter& Value(std::optional<double> v);
  JsonWriter& Value(long v);
  JsonWriter& Value(size_t v) { return Value(static_cast<long>(v)); }
  JsonWriter& Value(int v) { return Value(static_cast<long>(v)); }
  JsonWriter& Value(bool v);
  JsonWriter& Value(const std::string& v);
  JsonWriter& Value(const char* v);
  JsonWriter& Null();
  const std::string& str() const { return out_; }

  static std::string Quote(const std::string& s);

 private:
  void Separate();
  void Indent();
  // Tree mode: where the next value goes (after its key, or appended).
  JsonValue* Place(JsonValue::Kind kind);
  JsonValue* tree_ = nullptr;
  std::vector<JsonValue*> open_;  // tree mode: the open containers
  std::string key_;               // tree mode: the key of the next member
  static void AppendQuoted(std::string* out, std::string_view text);
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written yet
  bool after_key_ = false;
};

}  // namespace incal

#endif  // INCAL_JSON_WRITER_H_
