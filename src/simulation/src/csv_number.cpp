#include "csv_number.h"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdint>

namespace vbi::simulation::csv {

namespace {

constexpr std::uint64_t kPow10[] = {1ull,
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
                                    100000000000000000ull};

int digit_count(std::uint64_t v) {
  int n = 1;
  while (n < 18 && v >= kPow10[n]) ++n;
  return n;
}

// The n decimal digits of v (n >= digits of v), two at a time.
void digits_of(std::uint32_t v, int n, char* d) {
  static constexpr char kPairs[] =
      "0001020304050607080910111213141516171819202122232425262728293031323334353637383940414243"
      "4445464748495051525354555657585960616263646566676869707172737475767778798081828384858687"
      "888990919293949596979899";
  for (; n >= 2; n -= 2, v /= 100) {
    d[n - 2] = kPairs[2 * (v % 100)];
    d[n - 1] = kPairs[2 * (v % 100) + 1];
  }
  if (n == 1) d[0] = static_cast<char>('0' + v);
}

char* slow(double x, char* out) { return fmt::format_to(out, FMT_COMPILE("{:.9g}"), x); }

// x's significant digits rounded to `keep` (the shortest-form argument of write_g9, with
// `keep` for nine) and the decimal exponent of the first; false where that argument does
// not hold (zero, subnormal, infinite, NaN, or a shortest form of keep + 1 digits).
bool rounded_digits(double x, int keep, std::uint64_t& s, int& exp10) {
  if (!std::isnormal(x)) return false;
  const auto dec = fmt::detail::dragonbox::to_decimal(x);
  s = dec.significand;
  const int nd = digit_count(s);
  if (nd == keep + 1) return false;
  exp10 = nd - 1 + dec.exponent;
  if (nd > keep + 1) {
    const std::uint64_t p = kPow10[nd - keep];
    const std::uint64_t r = s % p;
    s /= p;
    if (r >= p / 2 && ++s == kPow10[keep]) {
      s = kPow10[keep - 1];
      ++exp10;
    }
  }
  return true;
}

char* write_exponent(int exp10, char* out) {
  *out++ = 'e';
  *out++ = exp10 < 0 ? '-' : '+';
  const int a = exp10 < 0 ? -exp10 : exp10;
  if (a >= 100) *out++ = static_cast<char>('0' + a / 100);
  *out++ = static_cast<char>('0' + a / 10 % 10);
  *out++ = static_cast<char>('0' + a % 10);
  return out;
}

}  // namespace

// From the shortest decimal D that reads back as x (Dragonbox, fmt's own shortest-form
// algorithm: Jeon, "Dragonbox: a new floating-point binary-to-decimal conversion algorithm",
// 2020), rounded to nine digits. Why that is the correctly rounded x:
//  - D has 11 or more digits: were a nine-digit rounding boundary (a decimal of at most ten
//    digits) between x and D, it would lie in x's rounding interval with them and read
//    back as x, so D would not be the shortest. Rounding D itself cannot tie either: its
//    last digit is not zero.
//  - D has at most nine digits: x lies within half an ulp (< 2^-53 |x|) of D, far closer
//    than a nine-digit boundary (half a unit in the ninth digit, > 5e-10 |x|) can be.
//  - Ten digits (D may be a boundary itself), zeros, subnormals (whose ulp is not small
//    against |x|), infinities and NaN: fmt's exact formatting.
// Then printf's %g layout for precision 9: fixed if -4 <= exponent < 9, else d.ddde+XX,
// trailing zeros dropped either way (C11 7.21.6.1).
char* write_g9(double x, char* out) {
  std::uint64_t s = 0;
  int exp10 = 0;
  if (!rounded_digits(x, 9, s, exp10)) return slow(x, out);
  char digits[20];
  int n = digit_count(s);
  digits_of(static_cast<std::uint32_t>(s), n, digits);  // s < 10^9 now
  while (n > 1 && digits[n - 1] == '0') --n;
  if (x < 0) *out++ = '-';
  if (exp10 < -4 || exp10 >= 9) {
    *out++ = digits[0];
    if (n > 1) {
      *out++ = '.';
      for (int i = 1; i < n; ++i) *out++ = digits[i];
    }
    out = write_exponent(exp10, out);
  } else if (exp10 >= 0) {
    for (int i = 0; i <= exp10; ++i) *out++ = i < n ? digits[i] : '0';
    if (n > exp10 + 1) {
      *out++ = '.';
      for (int i = exp10 + 1; i < n; ++i) *out++ = digits[i];
    }
  } else {
    *out++ = '0';
    *out++ = '.';
    for (int i = 0; i < -exp10 - 1; ++i) *out++ = '0';
    for (int i = 0; i < n; ++i) *out++ = digits[i];
  }
  return out;
}

// Seven significant digits by the same argument (a seven-digit boundary is half a unit in
// the seventh digit away, > 5e-8 |x|), in printf's %e layout: d.dddddde+XX, zeros kept.
char* write_e6(double x, char* out) {
  std::uint64_t s = 0;
  int exp10 = 0;
  if (!rounded_digits(x, 7, s, exp10)) return fmt::format_to(out, FMT_COMPILE("{:.6e}"), x);
  s *= kPow10[7 - digit_count(s)];  // a shorter form padded with zeros to seven digits
  char digits[7];
  digits_of(static_cast<std::uint32_t>(s), 7, digits);
  if (x < 0) *out++ = '-';
  *out++ = digits[0];
  *out++ = '.';
  for (int i = 1; i < 7; ++i) *out++ = digits[i];
  return write_exponent(exp10, out);
}

}  // namespace vbi::simulation::csv
