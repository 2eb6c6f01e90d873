#include "incal/json_writer.h"

#include <cmath>
#include <cstdio>

#include "incal/number_text.h"
#include "incal/utf8.h"

namespace incal {

JsonValue* JsonWriter::Place(JsonValue::Kind kind) {
  JsonValue* v = tree_;
  if (!open_.empty()) {
    JsonValue* c = open_.back();
    if (c->kind == JsonValue::kObject) {
      c->members.emplace_back(std::move(key_), JsonValue());
      key_.clear();
      v = &c->members.back().second;
    } else {
      c->items.emplace_back();
      v = &c->items.back();
    }
  }
  v->kind = kind;
  return v;
}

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
  if (tree_) {
    open_.push_back(Place(JsonValue::kObject));
    return *this;
  }
  Separate();
  out_ += '{';
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::EndObject() {
  if (tree_) {
    open_.pop_back();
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
  if (tree_) {
    open_.push_back(Place(JsonValue::kArray));
    return *this;
  }
  Separate();
  out_ += '[';
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::EndArray() {
  if (tree_) {
    open_.pop_back();
    return *this;
  }
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) Indent();
  out_ += ']';
  return *this;
}
JsonWriter& JsonWriter::Key(std::string_view k) {
  if (tree_) {
    key_.assign(k.data(), k.size());
    return *this;
  }
  Separate();
  AppendQuoted(&out_, k);
  out_ += ": ";
  after_key_ = true;
  return *this;
}
JsonWriter& JsonWriter::Value(double v) {
  if (tree_) {
    if (std::isfinite(v)) Place(JsonValue::kDouble)->number = v;
    else Place(JsonValue::kNull);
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
JsonWriter& JsonWriter::Value(std::optional<double> v) { return v ? Value(*v) : Null(); }
JsonWriter& JsonWriter::Value(long v) {
  if (tree_) {
    Place(JsonValue::kInt)->integer = v;
    return *this;
  }
  Separate();
  out_ += std::to_string(v);
  return *this;
}
JsonWriter& JsonWriter::Value(bool v) {
  if (tree_) {
    Place(JsonValue::kBool)->boolean = v;
    return *this;
  }
  Separate();
  out_ += v ? "true" : "false";
  return *this;
}
JsonWriter& JsonWriter::Value(const std::string& v) {
  if (tree_) {
    Place(JsonValue::kString)->text = ToValidUtf8(v);
    return *this;
  }
  Separate();
  AppendQuoted(&out_, v);
  return *this;
}
JsonWriter& JsonWriter::Value(const char* v) {
  if (tree_) {
    Place(JsonValue::kString)->text = ToValidUtf8(v);
    return *this;
  }
  Separate();
  AppendQuoted(&out_, v);
  return *this;
}
JsonWriter& JsonWriter::Null() {
  if (tree_) {
    Place(JsonValue::kNull);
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
