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
  out->append(buf, static_cast<size_t>(FormatGeneral(buf, v, precision) - buf));  // (a pointer pair takes a slower path)
}
inline std::string FormatG(double v, int precision) {
  std::string s;
  AppendG(&s, v, precision);
  return s;
}
// printf("%.<decimals>f", v) into out[0..400), returning the end: exact
// integer arithmetic while |v| * 10^decimals < 10^19, std::to_chars beyond.
char* FormatFixed(char* out, double v, int decimals);

inline void AppendFixed(std::string* out, double v, int decimals) {
  char buf[400];
  out->append(buf, static_cast<size_t>(FormatFixed(buf, v, decimals) - buf));
}

// One number through a printf format ("%.3g deg"), for messages and reports.
inline std::string FormatPrintf(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace incal

#endif  // INCAL_NUMBER_TEXT_H_
