// Numbers as text for the files incal writes: the same characters as
// printf's %.Pg and %.Pf, from std::to_chars (several times faster; the
// writers of large outputs spend most of their time here).
#ifndef INCAL_NUMBER_TEXT_H_
#define INCAL_NUMBER_TEXT_H_

#include <charconv>
#include <cstdio>
#include <string>

namespace incal {

// printf("%.<precision>g", v) into out[0..64), returning the end: exact
// integer arithmetic for the common magnitudes (about 4x faster than
// std::to_chars with a precision), std::to_chars for the rest.
char* FormatGeneral(char* out, double v, int precision);

inline void AppendG(std::string* out, double v, int precision) {
  char buf[64];
  out->append(buf, FormatGeneral(buf, v, precision));
}
inline std::string FormatG(double v, int precision) {
  std::string s;
  AppendG(&s, v, precision);
  return s;
}
// printf("%.<decimals>f", v), for |v| well inside 1e300.
inline void AppendFixed(std::string* out, double v, int decimals) {
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  out->append(buf, r.ptr);
}

// One number through a printf format ("%.3g deg"), for messages and reports.
inline std::string FormatPrintf(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace incal

#endif  // INCAL_NUMBER_TEXT_H_
