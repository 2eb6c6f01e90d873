// Option parsing for plugin authors (header-only, part of the plugin SDK).
//
// A plugin receives its options as key/value text (incal_option). The host
// has already rejected unknown keys; this class turns values into typed
// settings and throws OptionError with a message that names the key, says
// what was expected and what was given. SDK glue catches it inside the
// plugin, so no exception ever crosses the C boundary.
#ifndef INCAL_SDK_OPTIONS_H_
#define INCAL_SDK_OPTIONS_H_

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "incal/plugin_abi.h"

namespace incal {
namespace sdk {

class OptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Options {
 public:
  Options() = default;
  Options(const incal_option* options, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      values_[options[i].key] = options[i].value;
      in_order_.emplace_back(options[i].key, options[i].value);
    }
  }

  bool Has(const std::string& key) const { return values_.count(key) != 0; }

  // Every key and value as given, in the config's order (for a plugin that
  // passes options through to a library, as ipopt does).
  const std::vector<std::pair<std::string, std::string>>& InOrder() const { return in_order_; }

  std::string GetChoice(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed) const {
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    for (const auto& a : allowed)
      if (a == it->second) return a;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw OptionError(key + ": expected one of " + list + "; got '" + it->second + "'");
  }

  double GetDouble(const std::string& key, double fallback, double min, double max) const {
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    const char* s = it->second.c_str();
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !(v == v))
      throw OptionError(key + ": expected a number; got '" + it->second + "'");
    if (v < min || v > max)
      throw OptionError(key + ": expected a value in [" + Format(min) + ", " + Format(max) +
                        "]; got " + it->second);
    return v;
  }

  long GetInt(const std::string& key, long fallback, long min, long max) const {
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    const char* s = it->second.c_str();
    char* end = nullptr;
    errno = 0;
    long v = std::strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0)
      throw OptionError(key + ": expected a whole number; got '" + it->second + "'");
    if (v < min || v > max)
      throw OptionError(key + ": expected a whole number in [" + std::to_string(min) + ", " +
                        std::to_string(max) + "]; got " + it->second);
    return v;
  }

  bool GetBool(const std::string& key, bool fallback) const {
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    const std::string& v = it->second;
    if (v == "true" || v == "yes" || v == "on") return true;
    if (v == "false" || v == "no" || v == "off") return false;
    throw OptionError(key + ": expected true or false; got '" + v + "'");
  }

 private:
  static std::string Format(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
  std::map<std::string, std::string> values_;
  std::vector<std::pair<std::string, std::string>> in_order_;
};

// Copies a message into a C error buffer (always NUL-terminated). Does not
// allocate, so it cannot throw inside a catch block.
inline void WriteError(const char* message, char* err, size_t err_len) noexcept {
  if (err == nullptr || err_len == 0) return;
  std::strncpy(err, message != nullptr ? message : "", err_len - 1);
  err[err_len - 1] = '\0';
}
inline void WriteError(const std::string& message, char* err, size_t err_len) noexcept {
  WriteError(message.c_str(), err, err_len);
}

// Runs body; any exception, of any type, becomes a nonzero return and a
// message in err, so that nothing C++ crosses the plugin boundary.
template <class Body>
int Guard(Body body, char* err, size_t err_len) noexcept {
  try {
    body();
    return 0;
  } catch (const std::exception& e) {
    WriteError(e.what(), err, err_len);
  } catch (...) {
    WriteError("an exception not derived from std::exception", err, err_len);
  }
  return 1;
}

}  // namespace sdk
}  // namespace incal

#endif  // INCAL_SDK_OPTIONS_H_
