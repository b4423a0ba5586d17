// detail::dft against the direct sum in long double, at lengths that go straight to the FFT
// (prime factors 2, 3, 5) and lengths that go through Bluestein's chirp z-transform (a prime
// factor above 5, among them the built-in study's history length 26,976 = 2^5 x 3 x 281).
// Tolerance: 1e-13 of sum |x_j| per bin: an FFT's round-off grows as log n ulp of that sum
// (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., sec. 24.1), and the
// chirp's three transforms of length m < 4 n stay far inside it.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "dft.h"

namespace {

using vbi::simulation::detail::dft;

std::vector<double> record(std::size_t n, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> z;
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j)
    x[j] = z(g) + 3.0 * std::sin(2 * std::numbers::pi * 7.3 * static_cast<double>(j) /
                                 static_cast<double>(n));
  return x;
}

// Bins k of the direct sum, with the phase j k reduced mod n in integers.
std::complex<long double> direct(const std::vector<double>& x, std::size_t k) {
  const std::size_t n = x.size();
  std::complex<long double> s = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const long double phase = -2.0L * std::numbers::pi_v<long double> *
                              static_cast<long double>((j * k) % n) / static_cast<long double>(n);
    s += static_cast<long double>(x[j]) *
         std::complex<long double>(std::cos(phase), std::sin(phase));
  }
  return s;
}

TEST(Dft, EqualsTheDirectSumAtEveryLength) {
  for (const std::size_t n : {1u, 2u, 7u, 60u, 97u, 128u, 843u, 1000u, 10201u, 26976u}) {
    const std::vector<double> x = record(n, static_cast<unsigned>(n));
    const std::vector<std::complex<double>> X = dft(x);
    ASSERT_EQ(X.size(), n);
    double scale = 0;
    for (double v : x) scale += std::abs(v);
    // Every bin of the short records; a spread of bins of the long ones (the direct sum is
    // O(n) per bin), the Nyquist and the sine's own among them.
    std::vector<std::size_t> bins;
    const std::size_t stride = n <= 1000 ? 1 : n / 97;
    for (std::size_t k = 0; k < n; k += stride) bins.push_back(k);
    bins.push_back(n / 2);
    bins.push_back(7);
    for (const std::size_t k : bins) {
      if (k >= n) continue;
      const std::complex<long double> ref = direct(x, k);
      EXPECT_NEAR(X[k].real(), static_cast<double>(ref.real()), 1e-13 * scale)
          << "n = " << n << ", k = " << k;
      EXPECT_NEAR(X[k].imag(), static_cast<double>(ref.imag()), 1e-13 * scale)
          << "n = " << n << ", k = " << k;
    }
  }
}

TEST(Dft, AnEmptyRecordHasNoBins) { EXPECT_TRUE(dft({}).empty()); }

}  // namespace
