#pragma once
// The discrete Fourier transform of a real record of any length, in O(n log n).
#include <complex>
#include <vector>

namespace vbi::simulation::detail {

/// X_k = sum_j x_j exp(-2 pi i j k / n) for k < n (n = x.size()). Lengths whose prime
/// factors are all 2, 3 or 5 go straight to Eigen's FFT (kissfft); others by Bluestein's
/// chirp z-transform on a power-of-two FFT. Why: kissfft takes a prime factor p > 5 with a
/// generic O(n p) butterfly, and the records here have the length of a run (26,976 history
/// rows on the built-in study: 2^5 x 3 x 281), which made the acceleration spectra most of
/// the output phase. Equal to the direct sum to round-off (a few ulp of sum |x_j| per bin).
std::vector<std::complex<double>> dft(const std::vector<double>& x);

}  // namespace vbi::simulation::detail
