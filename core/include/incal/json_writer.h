// A minimal streaming JSON writer (objects, arrays, numbers, strings).
// Non-finite numbers are written as null: JSON has no NaN.
#ifndef INCAL_JSON_WRITER_H_
#define INCAL_JSON_WRITER_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace incal {

class JsonWriter {
 public:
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
  static void AppendQuoted(std::string* out, std::string_view text);
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written yet
  bool after_key_ = false;
};

}  // namespace incal

#endif  // INCAL_JSON_WRITER_H_
