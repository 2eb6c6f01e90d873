#include "base/json_reader.h"

#include <cstdlib>
#include <cstring>

#include "base/errors.h"

namespace incal {

namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& where) : s_(text), where_(where) {}

  JsonValue Document() {
    JsonValue v = Value(0);
    Space();
    if (i_ != s_.size()) Fail("text after the document");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw ConfigError(where_ + ": byte " + std::to_string(i_) + ": " + what);
  }
  void Space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_;
  }
  bool Take(char c) {
    Space();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  void Expect(char c) {
    if (!Take(c)) Fail(std::string("expected '") + c + "'");
  }
  void Word(const char* w) {
    const size_t n = std::strlen(w);
    if (s_.compare(i_, n, w) != 0) Fail("unexpected character");
    i_ += n;
  }

  JsonValue Value(int depth) {
    if (depth > 200) Fail("nested too deeply");
    Space();
    if (i_ >= s_.size()) Fail("unexpected end");
    JsonValue v;
    const char c = s_[i_];
    if (c == '{') {
      v.type = JsonValue::Type::kObject;
      ++i_;
      if (Take('}')) return v;
      do {
        Space();
        std::string key = String();
        Expect(':');
        v.members.emplace_back(std::move(key), Value(depth + 1));
      } while (Take(','));
      Expect('}');
    } else if (c == '[') {
      v.type = JsonValue::Type::kArray;
      ++i_;
      if (Take(']')) return v;
      do v.items.push_back(Value(depth + 1));
      while (Take(','));
      Expect(']');
    } else if (c == '"') {
      v.type = JsonValue::Type::kString;
      v.text = String();
    } else if (c == 't' || c == 'f') {
      v.type = JsonValue::Type::kBoolean;
      v.boolean = c == 't';
      Word(v.boolean ? "true" : "false");
    } else if (c == 'n') {
      Word("null");
    } else {
      v.type = JsonValue::Type::kNumber;
      const char* start = s_.c_str() + i_;
      char* end = nullptr;
      v.number = std::strtod(start, &end);
      if (end == start || !(c == '-' || (c >= '0' && c <= '9'))) Fail("expected a value");
      i_ += static_cast<size_t>(end - start);
    }
    return v;
  }

  void AppendUtf8(unsigned code, std::string* out) {
    if (code < 0x80) {
      out->push_back(static_cast<char>(code));
    } else if (code < 0x800) {
      out->push_back(static_cast<char>(0xC0 | (code >> 6)));
      out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
    } else {
      out->push_back(static_cast<char>(0xE0 | (code >> 12)));
      out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
    }
  }

  std::string String() {
    if (i_ >= s_.size() || s_[i_] != '"') Fail("expected a string");
    ++i_;
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (i_ >= s_.size()) Fail("unexpected end in a string");
      c = s_[i_++];
      const char* simple = "\"\\/bfnrt";
      const char* mapped = "\"\\/\b\f\n\r\t";
      if (const char* p = std::strchr(simple, c); p && c) {
        out.push_back(mapped[p - simple]);
      } else if (c == 'u' && i_ + 4 <= s_.size()) {
        AppendUtf8(static_cast<unsigned>(std::strtoul(s_.substr(i_, 4).c_str(), nullptr, 16)), &out);
        i_ += 4;
      } else {
        Fail("a bad escape in a string");
      }
    }
    if (i_ >= s_.size()) Fail("unexpected end in a string");
    ++i_;
    return out;
  }

  const std::string& s_;
  const std::string& where_;
  size_t i_ = 0;
};

}  // namespace

const JsonValue* JsonValue::Find(const std::string& key) const {
  if (type != Type::kObject) return nullptr;
  for (const auto& m : members)
    if (m.first == key) return &m.second;
  return nullptr;
}

const JsonValue* JsonValue::At(std::initializer_list<const char*> keys) const {
  const JsonValue* v = this;
  for (const char* k : keys) {
    v = v->Find(k);
    if (!v) return nullptr;
  }
  return v;
}

JsonValue ParseJson(const std::string& text, const std::string& where) { return Parser(text, where).Document(); }

}  // namespace incal
