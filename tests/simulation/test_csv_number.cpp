// The history CSV's number formatter (src/simulation/src/csv_number.h) against the C
// library's printf("%.9g"), the format it stands in for: random bit patterns (every
// exponent, subnormals, infinities, NaN), decimals of nine, ten and eleven digits and the
// doubles next to them and to the nine-digit rounding boundaries between them (where a
// rounding from a shortest form could go wrong), and the edge values of the layout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "csv_number.h"

namespace {

std::string printf_as(const char* format, double x) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, format, x);
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string written(char* (*write)(double, char*), double x) {
  char buf[vbi::simulation::csv::kG9MaxChars];
  return std::string(buf, write(x, buf));
}

// The test values, each passed to `check`; the decimals near rounding boundaries have
// digits_lo to digits_hi digits.
template <class Check>
void values(int digits_lo, int digits_hi, Check&& check) {
  std::mt19937_64 g(20261216);
  for (int i = 0; i < 400000; ++i) {
    const std::uint64_t bits = g();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    check(x);
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200000; ++i) check(u(g) * std::pow(10.0, static_cast<int>(g() % 40) - 20));
  // m * 10^e with digits_lo to digits_hi digits of m, the midpoints (m + 1/2) * 10^(e-1)
  // between neighbours, and the doubles on either side of each.
  for (int i = 0; i < 100000; ++i) {
    const int digits = digits_lo + static_cast<int>(g() % (digits_hi - digits_lo + 1));
    const double lo = std::pow(10.0, digits - 1);
    const double m = std::floor(lo + static_cast<double>(g() % 1000000000ull) * (9.0 * lo / 1e9));
    const double scale = std::pow(10.0, static_cast<int>(g() % 40) - 20 - digits);
    for (double x : {m * scale, (m + 0.5) * scale}) {
      check(x);
      check(-x);
      check(std::nextafter(x, 0.0));
      check(std::nextafter(x, 2.0 * x));
    }
  }
  for (double x : {0.0,
                   -0.0,
                   1.0,
                   -1.0,
                   0.1,
                   1.0 / 3.0,
                   1e-5,
                   1e-4,
                   9.9999999995e-5,
                   99999999.95,
                   999999999.4,
                   999999999.5,
                   1e9,
                   123456789.0,
                   1234567890.0,
                   1e100,
                   1e-100,
                   2.2250738585072014e-308,
                   4.9406564584124654e-324,
                   1.7976931348623157e308,
                   HUGE_VAL,
                   -HUGE_VAL,
                   std::nan("")})
    check(x);
}

TEST(CsvNumber, WritesWhatPrintfG9Writes) {
  long checked = 0;
  values(9, 11, [&](double x) {
    ++checked;
    ASSERT_EQ(written(vbi::simulation::csv::write_g9, x), printf_as("%.9g", x))
        << "x = " << std::hexfloat << x;
  });
  EXPECT_GT(checked, 1000000);
}

TEST(CsvNumber, WritesWhatPrintfE6Writes) {
  long checked = 0;
  values(7, 9, [&](double x) {
    ++checked;
    ASSERT_EQ(written(vbi::simulation::csv::write_e6, x), printf_as("%.6e", x))
        << "x = " << std::hexfloat << x;
  });
  EXPECT_GT(checked, 1000000);
}

}  // namespace
