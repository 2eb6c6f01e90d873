// FormatGeneral against the C library's printf("%.Pg"), the definition it
// claims: random values over every magnitude, exact ties, the decades'
// edges where rounding carries, and the values it hands to std::to_chars.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "base/number_text.h"

namespace incal {
namespace {

// The C library's text for `format` ("%.*g", "%.*f"), and ours.
std::string Libc(const char* format, double v, int digits) {
  char buf[400];
  std::snprintf(buf, sizeof buf, format, digits, v);
  return buf;
}
std::string Ours(char* (*format)(char*, double, int), double v, int digits) {
  char buf[400];
  return std::string(buf, format(buf, v, digits));
}

std::string Printf(double v, int precision) { return Libc("%.*g", v, precision); }
std::string Fast(double v, int precision) { return Ours(FormatGeneral, v, precision); }

TEST(FormatGeneral, MatchesPrintfOnRandomValuesOfEveryMagnitude) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-40, 40);
  size_t checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    for (int precision : {1, 4, 9, 10, 12, 15, 17}) {
      ASSERT_EQ(Fast(v, precision), Printf(v, precision)) << "value " << Printf(v, 17) << " precision " << precision;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 1400000u);
}

TEST(FormatGeneral, MatchesPrintfOnRandomBitPatterns) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200000; ++i) {
    uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    for (int precision : {1, 9, 10, 17}) ASSERT_EQ(Fast(v, precision), Printf(v, precision)) << bits;
  }
}

// Near ties of the digit the precision cuts at: the double arithmetic must
// hand these to the exact path. (k + 1/2) * 10^-s for P-digit k and its
// neighbours a few ulps away, with 10^s a double and not.
TEST(FormatGeneral, MatchesPrintfNextToTies) {
  for (int precision : {1, 3, 4, 6, 9, 10, 15})
    for (double k : {1.0, 7.0, 123456789012345.0, 987654321.0, 4503599.0, 1000000000.0})
      for (int s = -5; s <= 26; s += 3) {
        const double digits = std::fmod(k, std::pow(10.0, precision)) + std::pow(10.0, precision - 1);
        double v = (digits + 0.5) / std::pow(10.0, s);
        for (int step = 0; step < 8; ++step) v = std::nextafter(v, 0.0);
        for (int step = 0; step < 16; ++step, v = std::nextafter(v, 1e300))
          for (double sv : {v, -v}) ASSERT_EQ(Fast(sv, precision), Printf(sv, precision)) << Printf(sv, 17);
      }
}

TEST(FormatGeneral, MatchesPrintfOnTiesAndCarries) {
  // Exact binary ties round to even; x.999.. carries into the next decade
  // and may switch between fixed and exponent form.
  const double values[] = {0.5,     1.5,      2.5,       0.125,    0.375,       1.25,    2.675,     1e-4,
                           9.5e-5,  0.000099999999995, 9.9999999995, 99999.99999, 999999999.5, 1e9, 1e15,
                           4.5e15,  123456789012345678.0, 9007199254740993.0, 0.1, 0.2, 0.3, 1.0 / 3,
                           50000.0, 43301.270189221932, -25000.0, 59.99999999999, 1e-300, 5e-324, 1e300,
                           std::numeric_limits<double>::max(), std::numeric_limits<double>::min(), 0.0, -0.0};
  for (double v : values)
    for (int precision = 1; precision <= 17; ++precision) {
      EXPECT_EQ(Fast(v, precision), Printf(v, precision)) << Printf(v, 17) << " %." << precision << "g";
      EXPECT_EQ(Fast(-v, precision), Printf(-v, precision)) << Printf(-v, 17) << " %." << precision << "g";
    }
  for (int k = -30; k <= 30; ++k) {
    const double p = std::pow(10.0, k);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, 1e308), 9.5 * p, 9.95 * p, 9.9999999995 * p})
      for (int precision = 1; precision <= 17; ++precision)  // the exponent is found by comparing with 10^k
        EXPECT_EQ(Fast(v, precision), Printf(v, precision)) << Printf(v, 17) << " %." << precision << "g";
  }
}

std::string PrintfFixed(double v, int decimals) { return Libc("%.*f", v, decimals); }
std::string FastFixed(double v, int decimals) { return Ours(FormatFixed, v, decimals); }

TEST(FormatFixed, MatchesPrintfOnRandomValuesTiesAndSigns) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-8, 22);
  for (int i = 0; i < 200000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    for (int decimals : {0, 1, 2, 3, 4, 5, 6, 7, 9})
      ASSERT_EQ(FastFixed(v, decimals), PrintfFixed(v, decimals)) << Printf(v, 17) << " %." << decimals << "f";
  }
  // Near ties: the double arithmetic of 0-6 decimals must hand these to the
  // exact path. (k + 1/2) / 10^D and its neighbours a few ulps away, at
  // plot-coordinate sizes and up to where 10^D |v| reaches 2^52.
  for (int decimals = 0; decimals <= 6; ++decimals)
    for (double k : {0.0, 1.0, 7.0, 42.0, 599.0, 12345.0, 987654.0, 4.5e15 / std::pow(10.0, decimals), 1e9, 3e12}) {
      double v = (k + 0.5) / std::pow(10.0, decimals);
      for (int step = 0; step < 8; ++step) v = std::nextafter(v, 0.0);
      for (int step = 0; step < 16; ++step, v = std::nextafter(v, 1e300))
        for (double sv : {v, -v})
          ASSERT_EQ(FastFixed(sv, decimals), PrintfFixed(sv, decimals)) << Printf(sv, 17) << " %." << decimals << "f";
    }
  for (double v : {0.0, -0.0, 0.5, 1.5, 2.5, -2.5, 0.125, 0.375, 1.005, 2.675, -0.001, -0.004999, 599.995, 1e18, 1e19,
                   1e25, 123456789.125, std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()})
    for (int decimals = 0; decimals <= 17; ++decimals)
      EXPECT_EQ(FastFixed(v, decimals), PrintfFixed(v, decimals)) << Printf(v, 17) << " %." << decimals << "f";
}

TEST(FormatGeneral, NonFiniteValuesAsToChars) {
  // printf writes "inf"/"nan" too; to_chars' spelling is the one files had.
  EXPECT_EQ(Fast(std::numeric_limits<double>::infinity(), 9), "inf");
  EXPECT_EQ(Fast(-std::numeric_limits<double>::infinity(), 9), "-inf");
  EXPECT_EQ(Fast(std::numeric_limits<double>::quiet_NaN(), 9).find("nan") != std::string::npos, true);
}

}  // namespace
}  // namespace incal
