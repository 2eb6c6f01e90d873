#include "base/json_writer.h"

#include <cmath>
#include <cstdio>

#include "base/number_text.h"
#include "base/utf8.h"

namespace incal {

void JsonWriter::Indent() {
  out_ += '\n';
  out_.append(2 * first_.size(), ' ');
}

void JsonWriter::Separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (first_.empty()) return;
  if (!first_.back()) out_ += ',';
  first_.back() = false;
  Indent();
}

JsonWriter& JsonWriter::BeginObject() {
  if (sink_) {
    sink_->BeginObject();
    return *this;
  }
  Separate();
  out_ += '{';
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::EndObject() {
  if (sink_) {
    sink_->EndObject();
    return *this;
  }
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) Indent();
  out_ += '}';
  if (first_.empty()) out_ += '\n';
  return *this;
}
JsonWriter& JsonWriter::BeginArray() {
  if (sink_) {
    sink_->BeginArray();
    return *this;
  }
  Separate();
  out_ += '[';
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::EndArray() {
  if (sink_) {
    sink_->EndArray();
    return *this;
  }
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) Indent();
  out_ += ']';
  return *this;
}
JsonWriter& JsonWriter::Key(std::string_view k) {
  if (sink_) {
    sink_->Key(k);
    return *this;
  }
  Separate();
  AppendQuoted(&out_, k);
  out_ += ": ";
  after_key_ = true;
  return *this;
}
JsonWriter& JsonWriter::Value(double v) {
  if (sink_) {
    std::isfinite(v) ? sink_->Number(v) : sink_->Null();
    return *this;
  }
  Separate();
  if (!std::isfinite(v)) {
    out_ += "null";
    return *this;
  }
  AppendG(&out_, v, 12);  // as %.12g
  return *this;
}
JsonWriter& JsonWriter::ExactValue(double v) {
  if (sink_ || !std::isfinite(v)) return Value(v);
  Separate();
  AppendG(&out_, v, 17);  // reads back as the same double
  return *this;
}
JsonWriter& JsonWriter::Value(std::optional<double> v) { return v ? Value(*v) : Null(); }
JsonWriter& JsonWriter::Value(long v) {
  if (sink_) {
    sink_->Integer(v);
    return *this;
  }
  Separate();
  out_ += std::to_string(v);
  return *this;
}
JsonWriter& JsonWriter::Value(bool v) {
  if (sink_) {
    sink_->Boolean(v);
    return *this;
  }
  Separate();
  out_ += v ? "true" : "false";
  return *this;
}
JsonWriter& JsonWriter::Value(const std::string& v) {
  if (sink_) {
    sink_->Text(ToValidUtf8(v));
    return *this;
  }
  Separate();
  AppendQuoted(&out_, v);
  return *this;
}
JsonWriter& JsonWriter::Value(const char* v) {
  if (sink_) {
    sink_->Text(ToValidUtf8(v));
    return *this;
  }
  Separate();
  AppendQuoted(&out_, v);
  return *this;
}
JsonWriter& JsonWriter::Null() {
  if (sink_) {
    sink_->Null();
    return *this;
  }
  Separate();
  out_ += "null";
  return *this;
}

void JsonWriter::AppendQuoted(std::string* out, std::string_view text) {
  // Most texts (every key) are printable ASCII with nothing to escape.
  bool plain = true;
  for (unsigned char c : text)
    if (c < 0x20 || c >= 0x7f || c == '"' || c == '\\') {
      plain = false;
      break;
    }
  if (!plain) {
    *out += Quote(std::string(text));
    return;
  }
  *out += '"';
  out->append(text.data(), text.size());
  *out += '"';
}

std::string JsonWriter::Quote(const std::string& text) {
  // Input may carry any bytes (station names): JSON must be valid UTF-8.
  const std::string s = ToValidUtf8(text);
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

}  // namespace incal
