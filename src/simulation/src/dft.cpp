#include "dft.h"

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <unsupported/Eigen/FFT>

namespace vbi::simulation::detail {

namespace {

bool smooth(std::size_t n) {
  for (const std::size_t p : {2u, 3u, 5u})
    while (n % p == 0) n /= p;
  return n == 1;
}

}  // namespace

std::vector<std::complex<double>> dft(const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> X;
  if (n == 0) return X;
  if (n == 1) return {x[0]};  // Eigen's real transform does not take a single value
  Eigen::FFT<double> fft;
  if (smooth(n)) {
    fft.fwd(X, x);
    return X;
  }
  // Bluestein (1970): j k = (j^2 + k^2 - (k - j)^2) / 2 turns the transform into the
  // convolution X_k = c_k sum_j (x_j c_j) conj(c_(k-j)) with the chirp c_j = exp(-i pi j^2 / n),
  // done by FFTs of a power-of-two length m >= 2 n - 1 (the chirp wrapped to negative j).
  std::size_t m = 1;
  while (m < 2 * n - 1) m <<= 1;
  std::vector<std::complex<double>> chirp(n);
  for (std::size_t j = 0; j < n; ++j) {
    // j^2 mod 2n in integers: the phase stays exact for long records.
    const auto r = static_cast<double>((static_cast<std::uint64_t>(j) * j) % (2 * n));
    const double phase = -std::numbers::pi * r / static_cast<double>(n);
    chirp[j] = {std::cos(phase), std::sin(phase)};
  }
  std::vector<std::complex<double>> a(m, 0.0), b(m, 0.0), A, B, ab;
  for (std::size_t j = 0; j < n; ++j) a[j] = x[j] * chirp[j];
  b[0] = std::conj(chirp[0]);
  for (std::size_t j = 1; j < n; ++j) b[j] = b[m - j] = std::conj(chirp[j]);
  fft.fwd(A, a);
  fft.fwd(B, b);
  for (std::size_t k = 0; k < m; ++k) A[k] *= B[k];
  fft.inv(ab, A);  // Eigen's inverse divides by m
  X.resize(n);
  for (std::size_t k = 0; k < n; ++k) X[k] = chirp[k] * ab[k];
  return X;
}

}  // namespace vbi::simulation::detail
