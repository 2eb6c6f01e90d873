// A minimal streaming JSON writer (objects, arrays, numbers, strings).
// Non-finite numbers are written as null: JSON has no NaN. In sink mode it
// hands the same document to a JsonSink instead of writing text.
#ifndef INCAL_JSON_WRITER_H_
#define INCAL_JSON_WRITER_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace incal {

// Receives a document as events instead of text (JsonWriter's sink mode),
// numbers as the doubles themselves: for callers that build values of their
// own from it (the Python module), so no number crosses as text.
class JsonSink {
 public:
  virtual ~JsonSink() = default;
  virtual void BeginObject() = 0;
  virtual void EndObject() = 0;
  virtual void BeginArray() = 0;
  virtual void EndArray() = 0;
  virtual void Key(std::string_view key) = 0;  // the next value's, in an object
  virtual void Number(double v) = 0;          // finite (a non-finite one comes as Null)
  virtual void Integer(long v) = 0;
  virtual void Boolean(bool v) = 0;
  virtual void Text(const std::string& utf8) = 0;  // valid UTF-8
  virtual void Null() = 0;
};

class JsonWriter {
 public:
  JsonWriter() = default;
  // Sink mode: the document goes to *sink (which must outlive the writer);
  // str() stays empty.
  explicit JsonWriter(JsonSink* sink) : sink_(sink) {}

  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(std::string_view k);
  JsonWriter& Value(double v);
  JsonWriter& Value(std::optional<double> v);
  // With 17 significant digits (Value writes 12): the very double, for data
  // another program computes with (incal export's normal form).
  JsonWriter& ExactValue(double v);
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
  JsonSink* sink_ = nullptr;  // the caller's, outliving the writer; null: the text stays in out_
  static void AppendQuoted(std::string* out, std::string_view text);
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written yet
  bool after_key_ = false;
};

}  // namespace incal

#endif  // INCAL_JSON_WRITER_H_
