// The envelope's float kernel and the probes' double kernel (src/simulation/src/
// envelope_kernels.h) against references in higher precision, at station, step and mode counts that
// hit every tile edge and remainder. A reordered float sum stays within a few ulp (2^-24) of the
// sum of the absolute values of its terms (Higham, Accuracy and Stability of Numerical Algorithms,
// 2nd ed., eq. 4.4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "envelope_kernels.h"
#include "vbi/core/simd.h"

namespace {

// Station rows R (rows x n, leading dimension ldr) and states Q (cols x n, ldq) of uniform
// random floats, and rows_dot_columns' product of them in `out` (ldo), set to -7 first.
struct Product {
  std::vector<float> R, Q;
  std::vector<double> out;
};
Product random_product(std::mt19937& g, int n, int rows, int cols, long ldr, long ldq, long ldo) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Product p;
  p.R.resize(static_cast<std::size_t>(ldr * rows));
  p.Q.resize(static_cast<std::size_t>(ldq * cols));
  for (float& x : p.R) x = u(g);
  for (float& x : p.Q) x = u(g);
  const std::vector<float> zeros(static_cast<std::size_t>(n), 0.0f);
  p.out.assign(static_cast<std::size_t>(ldo * cols), -7.0);
  vbi::simulation::kernels::rows_dot_columns(n, rows, p.R.data(), ldr, cols, p.Q.data(), ldq,
                                             zeros.data(), p.out.data(), ldo);
  return p;
}

TEST(EnvelopeKernels, RowsDotColumnsIsTheProductOfTheStationRowsAndTheStates) {
  std::mt19937 g(5);
  for (int n : {1, 7, 16, 17, 33, 874})
    for (int rows : {1, 4, 5, 201})
      for (int cols : {1, 3, 64}) {
        const long ldr = n + 2, ldq = n + 1, ldo = rows + 3;
        const auto [R, Q, out] = random_product(g, n, rows, cols, ldr, ldq, ldo);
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
// a zero. station_extremes must fold exactly these numbers at every SIMD level, and
// rows_dot_columns must give them too at the AVX-512F level (a station's envelope does not
// depend on which of the two kernels the deck line picked).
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

TEST(EnvelopeKernels, StationExtremesFoldTheTileKernelsSums) {
  std::mt19937 g(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const bool avx512 = vbi::core::simd_level() == vbi::core::SimdLevel::avx512;
  for (int n : {1, 7, 8, 9, 16, 24, 33, 64})
    for (int rows : {1, 5, 16, 17, 201})
      for (int cols : {1, 3, 4, 7, 64}) {
        const long ldr = n + 2, ldq = n + 1, ldo = rows + 3;
        const long ldt = (rows + 15) / 16 * 16;
        std::vector<float> R(static_cast<std::size_t>(ldr * rows)),
            Q(static_cast<std::size_t>(ldq * cols)), zeros(static_cast<std::size_t>(n), 0.0f);
        for (float& x : R) x = u(g);
        for (float& x : Q) x = u(g);
        // Station 0 is a zero row (a support): its sums are exact zeros, +0 from the tiles,
        // and must stay +0 (a -0 minimum would print as "-0.000000e+00").
        for (int m = 0; m < n; ++m) R[m] = 0.0f;
        std::vector<float> Rt(static_cast<std::size_t>(ldt * n), 0.0f);
        for (int i = 0; i < rows; ++i)
          for (int m = 0; m < n; ++m) Rt[m * ldt + i] = R[i * ldr + m];
        // Start values the columns must beat (and ones they cannot), past `rows` a guard.
        const auto size = static_cast<std::size_t>(rows) + 3;
        std::vector<float> lo(size, 0.25f), hi(size, -0.25f), ab(size, 0.5f);
        lo[0] = 1e30f;
        hi[0] = -1e30f;
        ab[0] = 0.0f;
        const std::vector<float> lo0 = lo, hi0 = hi, ab0 = ab;
        vbi::simulation::kernels::station_extremes(n, rows, Rt.data(), ldt, cols, Q.data(), ldq,
                                                   lo.data(), hi.data(), ab.data());
        std::vector<double> tiles(static_cast<std::size_t>(ldo * cols), -7.0);
        vbi::simulation::kernels::rows_dot_columns(n, rows, R.data(), ldr, cols, Q.data(), ldq,
                                                   zeros.data(), tiles.data(), ldo);
        for (int i = 0; i < rows; ++i) {
          const auto k = static_cast<std::size_t>(i);
          float want_lo = lo0[k], want_hi = hi0[k], want_ab = ab0[k];
          for (int j = 0; j < cols; ++j) {
            const float s = avx512_order(n, &R[i * ldr], &Q[j * ldq]);
            want_lo = std::min(want_lo, s);
            want_hi = std::max(want_hi, s);
            want_ab = std::max(want_ab, std::abs(s));
            if (avx512) {
              ASSERT_EQ(tiles[j * ldo + i], static_cast<double>(s))
                  << n << " modes, station " << i << ", step " << j;
            }
          }
          ASSERT_EQ(lo[k], want_lo) << n << " modes, " << cols << " steps, station " << i;
          ASSERT_EQ(hi[k], want_hi) << n << " modes, " << cols << " steps, station " << i;
          ASSERT_EQ(ab[k], want_ab) << n << " modes, " << cols << " steps, station " << i;
        }
        EXPECT_FALSE(std::signbit(lo[0]) || std::signbit(hi[0])) << n << " modes";
        for (std::size_t k = static_cast<std::size_t>(rows); k < size; ++k) {
          ASSERT_EQ(lo[k], 0.25f);
          ASSERT_EQ(hi[k], -0.25f);
          ASSERT_EQ(ab[k], 0.5f);
        }
      }
}

// rows_dot_columns takes the modes in chunks (of at most 768, whole multiples of sixteen) so
// that a row tile stays in L1; each lane must still sum its modes in the one order written out
// above, so the chunked sums are those of one pass. At mode counts below, at and past a chunk
// and across several, and at step counts past one group of sixteen column tiles (64 steps).
TEST(EnvelopeKernels, RowsDotColumnsSumInTheTileOrderAcrossChunksOfModes) {
  if (vbi::core::simd_level() != vbi::core::SimdLevel::avx512)
    GTEST_SKIP() << "the order is written out for the AVX-512F tiles";
  std::mt19937 g(17);
  for (int n : {767, 768, 769, 1387, 1537, 2400})
    for (int rows : {3, 9})
      for (int cols : {5, 64, 65, 130}) {
        const long ldr = n + 5, ldq = n + 3, ldo = rows + 1;
        const auto [R, Q, out] = random_product(g, n, rows, cols, ldr, ldq, ldo);
        for (int j = 0; j < cols; ++j) {
          for (int i = 0; i < rows; ++i)
            ASSERT_EQ(out[j * ldo + i],
                      static_cast<double>(avx512_order(n, &R[i * ldr], &Q[j * ldq])))
                << n << " modes, station " << i << ", step " << j << " of " << cols;
          ASSERT_EQ(out[j * ldo + rows], -7.0);
        }
      }
}

// The three products of each probe's row with a step's state, against long double sums, at
// lengths below, at and between the 4-, 8- and 16-mode blocks and the study's 1,387 modes, for
// one and several probes with a padded leading dimension. A reordered double sum stays within
// a few ulp (2^-53) of the sum of the absolute values of its terms (Higham, eq. 4.4).
TEST(EnvelopeKernels, ProbeProductsAreEachProbesDeflectionVelocityAndAcceleration) {
  std::mt19937 g(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {1, 3, 4, 7, 8, 9, 15, 16, 17, 31, 33, 1387})
    for (int probes : {1, 2, 3}) {
      const long ldr = n + 5;
      std::vector<double> R(static_cast<std::size_t>(ldr * probes)), d(n), v(n), a(n);
      for (auto* x : {&R, &d, &v, &a})
        for (double& e : *x) e = u(g);
      std::vector<double> out[3];
      for (auto& o : out) o.assign(static_cast<std::size_t>(probes), -7.0);
      vbi::simulation::kernels::probe_products(n, probes, R.data(), ldr, d.data(), v.data(),
                                               a.data(), out[0].data(), out[1].data(),
                                               out[2].data());
      for (int p = 0; p < probes; ++p) {
        const double* r = R.data() + p * ldr;
        const std::vector<double>* vecs[3] = {&d, &v, &a};
        for (int q = 0; q < 3; ++q) {
          long double ref = 0, mag = 0;
          for (int m = 0; m < n; ++m) {
            ref += static_cast<long double>(r[m]) * (*vecs[q])[m];
            mag += std::abs(static_cast<long double>(r[m]) * (*vecs[q])[m]);
          }
          ASSERT_NEAR(out[q][p], static_cast<double>(ref), 16 * 1.2e-16 * static_cast<double>(mag))
              << n << " modes, probe " << p << ", quantity " << q;
        }
      }
    }
}

}  // namespace
