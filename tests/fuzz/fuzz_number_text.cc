// libFuzzer harness: incal's %.Pg and %.Nf formatters against the C
// library's printf, the definition they claim, on any bit pattern and
// precision. A difference aborts.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "base/number_text.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 9) return 0;
  double v;
  std::memcpy(&v, data, sizeof v);
  const int digits = data[8] % 18;  // 0..17
  char ours[400], libc[400];
  std::string a(ours, incal::FormatGeneral(ours, v, digits == 0 ? 1 : digits));
  std::snprintf(libc, sizeof libc, "%.*g", digits == 0 ? 1 : digits, v);
  if (a != libc && !(v != v)) {  // nan's sign spelling is to_chars', not printf's
    std::fprintf(stderr, "FormatGeneral(%.17g, %d) = %s, printf %s\n", v, digits, a.c_str(), libc);
    std::abort();
  }
  std::string b(ours, incal::FormatFixed(ours, v, digits));
  std::snprintf(libc, sizeof libc, "%.*f", digits, v);
  if (b != libc && !(v != v)) {
    std::fprintf(stderr, "FormatFixed(%.17g, %d) = %s, printf %s\n", v, digits, b.c_str(), libc);
    std::abort();
  }
  return 0;
}
