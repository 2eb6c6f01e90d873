#include "base/number_text.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace incal {
namespace {

using u128 = unsigned __int128;

constexpr uint64_t kPow10[20] = {1ull,
                                 10ull,
                                 100ull,
                                 1000ull,
                                 10000ull,
                                 100000ull,
                                 1000000ull,
                                 10000000ull,
                                 100000000ull,
                                 1000000000ull,
                                 10000000000ull,
                                 100000000000ull,
                                 1000000000000ull,
                                 10000000000000ull,
                                 100000000000000ull,
                                 1000000000000000ull,
                                 10000000000000000ull,
                                 100000000000000000ull,
                                 1000000000000000000ull,
                                 10000000000000000000ull};

// 10^k exactly, for k <= 22.
constexpr double kExact10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The smallest double at or above 10^k, for k in [-20, 22]: a value at or
// above it is at or above 10^k itself, so the exponent found with it is never
// one too high (the nearest double to 10^-6, for one, lies below 10^-6).
constexpr double kPowers10[43] = {
    0x1.79ca10c924224p-67, 0x1.d83c94fb6d2adp-64, 0x1.2725dd1d243acp-60, 0x1.70ef54646d497p-57, 0x1.cd2b297d889bdp-54,
    0x1.203af9ee75616p-50, 0x1.6849b86a12b9cp-47, 0x1.c25c268497682p-44, 0x1.19799812dea12p-40, 0x1.5fd7fe1796496p-37,
    0x1.b7cdfd9d7bdbbp-34, 0x1.12e0be826d695p-30, 0x1.5798ee2308c3ap-27, 0x1.ad7f29abcaf49p-24, 0x1.0c6f7a0b5ed8ep-20,
    0x1.4f8b588e368f1p-17, 0x1.a36e2eb1c432dp-14, 0x1.0624dd2f1a9fcp-10, 0x1.47ae147ae147bp-7,  0x1.999999999999ap-4,
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
    1e19, 1e20, 1e21, 1e22};

// round(a * 10^s) for a > 0 in double arithmetic (FormatGeneral's and
// FixedFast's first try): the product p is within half an ulp of the exact
// value, so unless p's fraction is that close to one half, rounding p rounds
// the exact value. False when 10^s is not a double, the product reaches 2^52
// or it lies within an ulp of a tie (the caller then takes the exact path).
inline bool RoundScaledDouble(double a, int s, uint64_t* n) {
  if (s < 0 || s > 22) return false;
  const double p = a * kExact10[s];
  if (!(p < 4503599627370496.0)) return false;  // 2^52
  const uint64_t whole = static_cast<uint64_t>(p);  // floor: 0 <= p < 2^52 (one instruction; std::floor is several)
  const double d = p - static_cast<double>(whole);
  if (std::fabs(d - 0.5) <= p * 2.3e-16) return false;  // 2.3e-16 p > half an ulp of p
  *n = whole + (d > 0.5 ? 1 : 0);
  return true;
}

u128 Pow10Wide(int k) {  // k <= 38
  return k < 20 ? u128(kPow10[k]) : u128(kPow10[19]) * kPow10[k - 19];
}

// round(m * 2^q * 10^s) to nearest, ties to even, exactly; false when the
// operands leave 128 bits (the caller falls back).
bool RoundScaled(uint64_t m, int q, int s, uint64_t* n) {
  if (q >= 0 || q < -127) return false;  // |v| >= 2^52 or tiny: not the common case
  const int k = -q;
  if (s >= 0) {
    if (s > 22) return false;
    const u128 t = u128(m) * Pow10Wide(s);  // < 2^53 * 2^74
    const u128 floor = k == 128 ? 0 : t >> k;
    const u128 rem = t - (floor << k);
    const u128 half = u128(1) << (k - 1);
    u128 r = floor + (rem > half || (rem == half && (floor & 1)) ? 1 : 0);
    if (r >> 64) return false;
    *n = static_cast<uint64_t>(r);
    return true;
  }
  // m / (2^k * 10^t)
  const int t = -s;
  if (t > 38 || k + 3.33 * t > 126) return false;
  const u128 d = Pow10Wide(t) << k;
  const u128 floor = u128(m) / d;
  const u128 rem = u128(m) - floor * d;
  const u128 twice = rem << 1;
  const u128 r = floor + (twice > d || (twice == d && (floor & 1)) ? 1 : 0);
  *n = static_cast<uint64_t>(r);
  return true;
}

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Exactly `count` digits, leading zeros kept: groups of four from the right,
// whose two pairs do not wait on each other (one chain of divisions by 100
// was the longest wait of the formatters).
char* WriteDigits(char* p, uint64_t n, int count) {
  int i = count;
  while (i >= 4) {
    const uint64_t q = n / 10000;
    const uint32_t g = static_cast<uint32_t>(n - q * 10000);
    std::memcpy(p + i - 4, kPairs + 2 * (g / 100), 2);
    std::memcpy(p + i - 2, kPairs + 2 * (g % 100), 2);
    n = q;
    i -= 4;
  }
  if (i >= 2) {
    std::memcpy(p + i - 2, kPairs + 2 * (n % 100), 2);
    n /= 100;
    i -= 2;
  }
  if (i == 1) p[0] = static_cast<char>('0' + n);
  return p + count;
}

// The `precision` significant digits of |v| = m * 2^q rounded, as an
// integer n in [10^(P-1), 10^P), and v's decimal exponent e; false when
// the exact paths leave their range (the caller falls back to to_chars).
bool SignificantDigits(double magnitude, uint64_t m, int q, int precision, uint64_t* n, int* e_out) {
  // floor(log10 |v|), possibly one too low; corrected below.
  // (78913 / 2^18 = log10 2 to 6e-8; exact floor for |q| < 2700.)
  int e = ((q + 52) * 78913) >> 18;
  // One too low about a third of the time: settled by one comparison here
  // instead of a second rounding below.
  if (e >= -21 && e <= 21 && magnitude >= kPowers10[e + 21]) ++e;  // 10^(e+1)
  for (int attempt = 0;; ++attempt) {
    if (attempt == 3 || !(RoundScaledDouble(magnitude, precision - 1 - e, n) ||
                          RoundScaled(m, q, precision - 1 - e, n)))
      return false;
    if (*n > kPow10[precision]) {
      ++e;
      continue;
    }
    if (*n < kPow10[precision - 1]) {
      --e;
      continue;
    }
    break;
  }
  // Rounded up to 10^P (or e was one low): the same digits one decade up.
  if (*n == kPow10[precision]) *n = kPow10[precision - 1], ++e;
  *e_out = e;
  return true;
}

// n's `digits` digits with the point placed for exponent e, as %g places
// them. The digits once (divisions by constants), then cut where the point
// goes: a division by a variable power of ten costs more than all the
// rest. Digits are moved 20 bytes at a time, whatever their count: a copy
// of known size is a few instructions, one of variable size a call. The
// bytes beyond a number's end land inside out[0..64) and are not part of
// it (at most 39 are written: sign, 17 digits, point, 20).
char* PlaceDigits(char* p, uint64_t n, int digits, int e, int precision) {
  char d[40] = {};
  WriteDigits(d, n, digits);
  auto put20 = [](char* to, const char* from) { std::memcpy(to, from, 20); };
  if (e < -4 || e >= precision) {  // d.ddde+XX
    *p++ = d[0];
    if (digits > 1) {
      *p++ = '.';
      put20(p, d + 1);
      p += digits - 1;
    }
    *p++ = 'e';
    *p++ = e < 0 ? '-' : '+';
    const int a = e < 0 ? -e : e;
    if (a >= 100) *p++ = static_cast<char>('0' + a / 100);
    *p++ = static_cast<char>('0' + a / 10 % 10);
    *p++ = static_cast<char>('0' + a % 10);
    return p;
  }
  if (e < 0) {  // 0.000ddd
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -e - 1; ++i) *p++ = '0';
    put20(p, d);
    return p + digits;
  }
  if (digits <= e + 1) {  // an integer: ddd000
    put20(p, d);
    p += digits;
    for (int i = digits; i < e + 1; ++i) *p++ = '0';
    return p;
  }
  put20(p, d);
  p += e + 1;
  *p++ = '.';
  put20(p, d + e + 1);
  return p + digits - e - 1;
}

}  // namespace

char* FormatGeneral(char* out, double v, int precision) {
  if (precision <= 0) precision = 1;
  if (precision > 17 || !std::isfinite(v)) return std::to_chars(out, out + 64, v, std::chars_format::general, precision).ptr;
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  char* p = out;
  if (bits >> 63) *p++ = '-';
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased == 0) {
    if ((bits << 1) == 0) {  // +-0
      *p++ = '0';
      return p;
    }
    return std::to_chars(out, out + 64, v, std::chars_format::general, precision).ptr;  // subnormal
  }
  const uint64_t m = (bits & ((uint64_t(1) << 52) - 1)) | (uint64_t(1) << 52);
  const int q = biased - 1075;  // |v| = m * 2^q
  uint64_t n = 0;
  int e = 0;
  if (!SignificantDigits(std::fabs(v), m, q, precision, &n, &e))
    return std::to_chars(out, out + 64, v, std::chars_format::general, precision).ptr;
  // Significant digits without printf's trailing zeros (no '#' flag).
  int digits = precision;
  while (digits > 1 && n % 10 == 0) n /= 10, --digits;
  return PlaceDigits(p, n, digits, e, precision);
}

namespace {


// %.Df of a > 0 by RoundScaledDouble; false where it declines (the caller
// takes the exact path). The plot coordinates of the HTML reports are most
// of these.
template <int D>
bool FixedFast(char* out, double a, char** end) {
  uint64_t n = 0;
  if (!RoundScaledDouble(a, D, &n)) return false;
  constexpr uint64_t scale = static_cast<uint64_t>(kPow10[D]);
  const uint64_t whole = n / scale;
  // The whole part in as many digits as it has (plot coordinates have up to
  // four, so those are counted by comparisons).
  int count = 1;
  if (whole >= 10000) {
    for (uint64_t w = whole / 10000; w; w /= 10) ++count;
    count += 3;
  } else {
    count += (whole >= 10) + (whole >= 100) + (whole >= 1000);
  }
  char* p_out = WriteDigits(out, whole, count);
  if (D > 0) {
    *p_out++ = '.';
    p_out = WriteDigits(p_out, n % scale, D);
  }
  *end = p_out;
  return true;
}


// printf's %.Nf exactly, for any value.
char* FormatFixedExact(char* out, double v, int decimals) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  uint64_t n = 0;
  const uint64_t m = (bits & ((uint64_t(1) << 52) - 1)) | (uint64_t(1) << 52);
  const bool zero = (bits << 1) == 0;
  if (decimals > 17 || biased == 0x7ff || (biased == 0 && !zero) ||
      (!zero && (!RoundScaled(m, biased - 1075, decimals, &n) || n >= kPow10[19])))
    return std::to_chars(out, out + 400, v, std::chars_format::fixed, decimals).ptr;
  char* p = out;
  if (bits >> 63) *p++ = '-';  // printf keeps the sign of what rounds to zero
  const uint64_t scale = kPow10[decimals];
  const uint64_t whole = n / scale;
  char digits[20];
  int count = 0;
  for (uint64_t w = whole; count == 0 || w; w /= 10) digits[count++] = static_cast<char>('0' + w % 10);
  while (count) *p++ = digits[--count];
  if (decimals == 0) return p;
  *p++ = '.';
  return WriteDigits(p, n % scale, decimals);
}

}  // namespace

char* FormatFixed(char* out, double v, int decimals) {
  if (decimals < 0) decimals = 0;
  if (v > 0 || v < 0) {  // finite or not; NaN fails both
    char* p = out;
    if (v < 0) *p++ = '-';
    const double a = std::fabs(v);
    char* end = nullptr;
    bool done = false;
    switch (decimals) {
      case 0: done = FixedFast<0>(p, a, &end); break;
      case 1: done = FixedFast<1>(p, a, &end); break;
      case 2: done = FixedFast<2>(p, a, &end); break;
      case 3: done = FixedFast<3>(p, a, &end); break;
      case 4: done = FixedFast<4>(p, a, &end); break;
      case 5: done = FixedFast<5>(p, a, &end); break;
      case 6: done = FixedFast<6>(p, a, &end); break;
      default: break;
    }
    if (done) return end;
  }
  return FormatFixedExact(out, v, decimals);
}

}  // namespace incal
