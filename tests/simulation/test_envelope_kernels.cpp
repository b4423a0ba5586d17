// The envelope's float kernel (src/simulation/src/envelope_kernels.h) against a double
// reference, at station, step and mode counts that hit every tile edge and remainder. A
// reordered float sum stays within a few ulp (2^-24) of the sum of the absolute values of its
// terms (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., eq. 4.4).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "envelope_kernels.h"
#include "vbi/core/simd.h"

namespace {

TEST(EnvelopeKernels, RowsDotColumnsIsTheProductOfTheStationRowsAndTheStates) {
  std::mt19937 g(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int n : {1, 7, 16, 17, 33, 874})
    for (int rows : {1, 4, 5, 201})
      for (int cols : {1, 3, 64}) {
        const long ldr = n + 2, ldq = n + 1, ldo = rows + 3;
        std::vector<float> R(static_cast<std::size_t>(ldr * rows)),
            Q(static_cast<std::size_t>(ldq * cols)), zeros(static_cast<std::size_t>(n), 0.0f);
        for (float& x : R) x = u(g);
        for (float& x : Q) x = u(g);
        std::vector<double> out(static_cast<std::size_t>(ldo * cols), -7.0);
        vbi::simulation::kernels::rows_dot_columns(n, rows, R.data(), ldr, cols, Q.data(), ldq,
                                                   zeros.data(), out.data(), ldo);
        for (int j = 0; j < cols; ++j) {
          for (int i = 0; i < rows; ++i) {
            double ref = 0, mag = 0;
            for (int m = 0; m < n; ++m) {
              ref += static_cast<double>(R[i * ldr + m]) * Q[j * ldq + m];
              mag += std::abs(static_cast<double>(R[i * ldr + m]) * Q[j * ldq + m]);
            }
            ASSERT_NEAR(out[j * ldo + i], ref, 32 * 6e-8 * mag)
                << n << " modes, station " << i << ", step " << j;
          }
          // Beyond the stations the output is untouched.
          for (long i = rows; i < ldo; ++i) ASSERT_EQ(out[j * ldo + i], -7.0);
        }
      }
}

// The order of operations of the AVX-512F tile kernel, written out: lane l sums the modes
// m = l mod 16 by FMA from zero, then the lane pairs (l, l + 8) are added in order of l to
// a zero. stations_dot_columns must give exactly these numbers at every SIMD level, and
// rows_dot_columns must too at the AVX-512F level (a station's envelope does not depend on
// which of the two kernels the deck line picked).
float avx512_order(int n, const float* r, const float* q) {
  float lanes[16];
  for (int l = 0; l < 16; ++l) {
    lanes[l] = 0.0f;
    for (int m = l; m < n; m += 16) lanes[l] = std::fma(r[m], q[m], lanes[l]);
  }
  float s = 0.0f;
  for (int l = 0; l < 8; ++l) s += lanes[l] + lanes[l + 8];
  return s;
}

TEST(EnvelopeKernels, StationsKernelSumsInTheTileKernelsOrder) {
  std::mt19937 g(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const bool avx512 = vbi::core::simd_level() == vbi::core::SimdLevel::avx512;
  for (int n : {1, 7, 8, 9, 16, 24, 33, 64})
    for (int rows : {1, 5, 16, 17, 201})
      for (int cols : {1, 3, 64}) {
        const long ldr = n + 2, ldq = n + 1, ldo = rows + 3;
        const long ldt = (rows + 15) / 16 * 16;
        std::vector<float> R(static_cast<std::size_t>(ldr * rows)),
            Q(static_cast<std::size_t>(ldq * cols)), zeros(static_cast<std::size_t>(n), 0.0f);
        for (float& x : R) x = u(g);
        for (float& x : Q) x = u(g);
        // Exact zeros times negative states: a zero row (a support station) must come out
        // +0 as from the tiles, not -0.
        for (int m = 0; m < n; ++m) R[m] = 0.0f;
        std::vector<float> Rt(static_cast<std::size_t>(ldt * n), 0.0f);
        for (int i = 0; i < rows; ++i)
          for (int m = 0; m < n; ++m) Rt[m * ldt + i] = R[i * ldr + m];
        std::vector<double> out(static_cast<std::size_t>(ldo * cols), -7.0), tiles = out;
        vbi::simulation::kernels::stations_dot_columns(n, rows, Rt.data(), ldt, cols, Q.data(), ldq,
                                                       out.data(), ldo);
        vbi::simulation::kernels::rows_dot_columns(n, rows, R.data(), ldr, cols, Q.data(), ldq,
                                                   zeros.data(), tiles.data(), ldo);
        for (int j = 0; j < cols; ++j) {
          for (int i = 0; i < rows; ++i) {
            const double want = avx512_order(n, &R[i * ldr], &Q[j * ldq]);
            const double got = out[j * ldo + i];
            ASSERT_EQ(got, want) << n << " modes, station " << i << ", step " << j;
            ASSERT_EQ(std::signbit(got), std::signbit(want)) << n << " modes, station " << i;
            if (avx512) {
              ASSERT_EQ(tiles[j * ldo + i], got) << n << " modes, station " << i;
              ASSERT_EQ(std::signbit(tiles[j * ldo + i]), std::signbit(got));
            }
          }
          for (long i = rows; i < ldo; ++i) ASSERT_EQ(out[j * ldo + i], -7.0);
        }
      }
}

}  // namespace
