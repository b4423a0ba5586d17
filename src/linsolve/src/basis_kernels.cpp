#include "basis_kernels.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "vbi/core/simd.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define VBI_X86_DISPATCH 1
#endif

namespace vbi::linsolve::kernels {
namespace {

// Rows [r0, n) of C = A B entry by entry: the portable variant, and the vector variants'
// tail rows.
void multiply_rows(long r0, long n, long m, long k, const double* A, long lda, const double* B,
                   long ldb, double* C, long ldc) {
  for (long c = 0; c < k; ++c) {
    const double* b = B + c * ldb;
    for (long r = r0; r < n; ++r) {
      double s = 0.0;
      for (long i = 0; i < m; ++i) s += A[r + i * lda] * b[i];
      C[r + c * ldc] = s;
    }
  }
}

// y_j for column j of A, from its eight lane sums: lanes added 0 to 7, then the rows past
// the last whole group of eight in order.
double finish_dot(const double lanes[8], long nb, long n, const double* a, const double* x) {
  double s = lanes[0];
  for (int l = 1; l < 8; ++l) s += lanes[l];
  for (long i = nb; i < n; ++i) s = std::fma(a[i], x[i], s);
  return s;
}

// The two Gram-Schmidt products take the columns four at a time over the whole length of
// w, the rows in vector steps of 8 (dot products: eight lanes) or of the register width
// (updates); one driver for both instruction sets, the rows past the last step in plain
// code with the same order of operations.
template <class Lanes>
void transpose_product_with(long n, long k, const double* A, long lda, const double* x, double* y) {
  const long nb = n - n % 8;
  long j = 0;
  for (; j + 4 <= k; j += 4) {
    const double* a[4] = {A + j * lda, A + (j + 1) * lda, A + (j + 2) * lda, A + (j + 3) * lda};
    alignas(64) double lanes[4][8];
    Lanes::dot4(nb, a, x, lanes);
    for (int q = 0; q < 4; ++q) y[j + q] = finish_dot(lanes[q], nb, n, a[q], x);
  }
  for (; j < k; ++j) {
    const double* a[4] = {A + j * lda, A + j * lda, A + j * lda, A + j * lda};
    alignas(64) double lanes[4][8];
    // The column in all four slots, so one kernel serves: it is read from memory once, the
    // other three slots' loads hit L1 (at most three such columns a pass).
    Lanes::dot4(nb, a, x, lanes);
    y[j] = finish_dot(lanes[0], nb, n, a[0], x);
  }
}

template <class Lanes>
void subtract_product_with(long n, long k, const double* A, long lda, const double* c, double* w) {
  const long nb = n - n % Lanes::kWidth;
  long j = 0;
  for (; j + 4 <= k; j += 4) {
    const double* a[4] = {A + j * lda, A + (j + 1) * lda, A + (j + 2) * lda, A + (j + 3) * lda};
    Lanes::subtract4(nb, a, c + j, w);
    for (long i = nb; i < n; ++i)
      for (int q = 0; q < 4; ++q) w[i] = std::fma(-a[q][i], c[j + q], w[i]);
  }
  for (; j < k; ++j) {
    const double* a = A + j * lda;
    Lanes::subtract1(nb, a, c[j], w);
    for (long i = nb; i < n; ++i) w[i] = std::fma(-a[i], c[j], w[i]);
  }
}

#ifdef VBI_X86_DISPATCH
struct Avx2Lanes {
  static constexpr long kWidth = 4;
  // Lanes 0-3 and 4-7 of each column in two registers.
  [[gnu::target("avx2,fma")]] static void dot4(long nb, const double* const a[4], const double* x,
                                               double lanes[4][8]) {
    __m256d lo[4], hi[4];
    for (int q = 0; q < 4; ++q) lo[q] = hi[q] = _mm256_setzero_pd();
    for (long i = 0; i < nb; i += 8) {
      const __m256d x0 = _mm256_loadu_pd(x + i), x1 = _mm256_loadu_pd(x + i + 4);
      for (int q = 0; q < 4; ++q) {
        lo[q] = _mm256_fmadd_pd(_mm256_loadu_pd(a[q] + i), x0, lo[q]);
        hi[q] = _mm256_fmadd_pd(_mm256_loadu_pd(a[q] + i + 4), x1, hi[q]);
      }
    }
    for (int q = 0; q < 4; ++q) {
      _mm256_store_pd(lanes[q], lo[q]);
      _mm256_store_pd(lanes[q] + 4, hi[q]);
    }
  }
  [[gnu::target("avx2,fma")]] static void subtract4(long nb, const double* const a[4],
                                                    const double* c, double* w) {
    __m256d cv[4];
    for (int q = 0; q < 4; ++q) cv[q] = _mm256_set1_pd(c[q]);
    for (long i = 0; i < nb; i += 4) {
      __m256d v = _mm256_loadu_pd(w + i);
      for (int q = 0; q < 4; ++q) v = _mm256_fnmadd_pd(_mm256_loadu_pd(a[q] + i), cv[q], v);
      _mm256_storeu_pd(w + i, v);
    }
  }
  [[gnu::target("avx2,fma")]] static void subtract1(long nb, const double* a, double c, double* w) {
    const __m256d cv = _mm256_set1_pd(c);
    for (long i = 0; i < nb; i += 4)
      _mm256_storeu_pd(w + i, _mm256_fnmadd_pd(_mm256_loadu_pd(a + i), cv, _mm256_loadu_pd(w + i)));
  }
};

struct Avx512Lanes {
  static constexpr long kWidth = 8;
  [[gnu::target("avx512f,avx2,fma")]] static void dot4(long nb, const double* const a[4],
                                                       const double* x, double lanes[4][8]) {
    __m512d acc[4];
    for (auto& v : acc) v = _mm512_setzero_pd();
    for (long i = 0; i < nb; i += 8) {
      const __m512d xv = _mm512_loadu_pd(x + i);
      for (int q = 0; q < 4; ++q) acc[q] = _mm512_fmadd_pd(_mm512_loadu_pd(a[q] + i), xv, acc[q]);
    }
    for (int q = 0; q < 4; ++q) _mm512_store_pd(lanes[q], acc[q]);
  }
  [[gnu::target("avx512f,avx2,fma")]] static void subtract4(long nb, const double* const a[4],
                                                            const double* c, double* w) {
    __m512d cv[4];
    for (int q = 0; q < 4; ++q) cv[q] = _mm512_set1_pd(c[q]);
    for (long i = 0; i < nb; i += 8) {
      __m512d v = _mm512_loadu_pd(w + i);
      for (int q = 0; q < 4; ++q) v = _mm512_fnmadd_pd(_mm512_loadu_pd(a[q] + i), cv[q], v);
      _mm512_storeu_pd(w + i, v);
    }
  }
  [[gnu::target("avx512f,avx2,fma")]] static void subtract1(long nb, const double* a, double c,
                                                            double* w) {
    const __m512d cv = _mm512_set1_pd(c);
    for (long i = 0; i < nb; i += 8)
      _mm512_storeu_pd(w + i, _mm512_fnmadd_pd(_mm512_loadu_pd(a + i), cv, _mm512_loadu_pd(w + i)));
  }
};

// Blocks of two registers of rows by four columns of C (eight accumulators), the i loop
// innermost: the block of A (2 W rows by m) stays in L1 while it meets every column
// group of B, so A streams from memory once.
[[gnu::target("avx2,fma")]] void multiply_avx2(long n, long m, long k, const double* A, long lda,
                                               const double* B, long ldb, double* C, long ldc) {
  constexpr long W = 4, R = 2 * W;
  const long nb = n - n % R;
  for (long r = 0; r < nb; r += R) {
    long c = 0;
    for (; c + 4 <= k; c += 4) {
      __m256d acc[2][4];
      for (auto& row : acc)
        for (auto& a : row) a = _mm256_setzero_pd();
      for (long i = 0; i < m; ++i) {
        const __m256d a0 = _mm256_loadu_pd(A + r + i * lda);
        const __m256d a1 = _mm256_loadu_pd(A + r + W + i * lda);
        for (int j = 0; j < 4; ++j) {
          const __m256d b = _mm256_broadcast_sd(B + i + (c + j) * ldb);
          acc[0][j] = _mm256_fmadd_pd(a0, b, acc[0][j]);
          acc[1][j] = _mm256_fmadd_pd(a1, b, acc[1][j]);
        }
      }
      for (int j = 0; j < 4; ++j) {
        _mm256_storeu_pd(C + r + (c + j) * ldc, acc[0][j]);
        _mm256_storeu_pd(C + r + W + (c + j) * ldc, acc[1][j]);
      }
    }
    for (; c < k; ++c) {
      __m256d s0 = _mm256_setzero_pd(), s1 = _mm256_setzero_pd();
      for (long i = 0; i < m; ++i) {
        const __m256d b = _mm256_broadcast_sd(B + i + c * ldb);
        s0 = _mm256_fmadd_pd(_mm256_loadu_pd(A + r + i * lda), b, s0);
        s1 = _mm256_fmadd_pd(_mm256_loadu_pd(A + r + W + i * lda), b, s1);
      }
      _mm256_storeu_pd(C + r + c * ldc, s0);
      _mm256_storeu_pd(C + r + W + c * ldc, s1);
    }
  }
  multiply_rows(nb, n, m, k, A, lda, B, ldb, C, ldc);
}

[[gnu::target("avx512f,avx2,fma")]] void multiply_avx512(long n, long m, long k, const double* A,
                                                         long lda, const double* B, long ldb,
                                                         double* C, long ldc) {
  constexpr long W = 8, R = 2 * W;
  const long nb = n - n % R;
  for (long r = 0; r < nb; r += R) {
    long c = 0;
    for (; c + 4 <= k; c += 4) {
      __m512d acc[2][4];
      for (auto& row : acc)
        for (auto& a : row) a = _mm512_setzero_pd();
      for (long i = 0; i < m; ++i) {
        const __m512d a0 = _mm512_loadu_pd(A + r + i * lda);
        const __m512d a1 = _mm512_loadu_pd(A + r + W + i * lda);
        for (int j = 0; j < 4; ++j) {
          const __m512d b = _mm512_set1_pd(B[i + (c + j) * ldb]);
          acc[0][j] = _mm512_fmadd_pd(a0, b, acc[0][j]);
          acc[1][j] = _mm512_fmadd_pd(a1, b, acc[1][j]);
        }
      }
      for (int j = 0; j < 4; ++j) {
        _mm512_storeu_pd(C + r + (c + j) * ldc, acc[0][j]);
        _mm512_storeu_pd(C + r + W + (c + j) * ldc, acc[1][j]);
      }
    }
    for (; c < k; ++c) {
      __m512d s0 = _mm512_setzero_pd(), s1 = _mm512_setzero_pd();
      for (long i = 0; i < m; ++i) {
        const __m512d b = _mm512_set1_pd(B[i + c * ldb]);
        s0 = _mm512_fmadd_pd(_mm512_loadu_pd(A + r + i * lda), b, s0);
        s1 = _mm512_fmadd_pd(_mm512_loadu_pd(A + r + W + i * lda), b, s1);
      }
      _mm512_storeu_pd(C + r + c * ldc, s0);
      _mm512_storeu_pd(C + r + W + c * ldc, s1);
    }
  }
  multiply_rows(nb, n, m, k, A, lda, B, ldb, C, ldc);
}
#endif

}  // namespace

void multiply(long n, long m, long k, const double* A, long lda, const double* B, long ldb,
              double* C, long ldc) {
#ifdef VBI_X86_DISPATCH
  const core::SimdLevel level = core::simd_level();
  if (level >= core::SimdLevel::avx512) return multiply_avx512(n, m, k, A, lda, B, ldb, C, ldc);
  if (level >= core::SimdLevel::avx2) return multiply_avx2(n, m, k, A, lda, B, ldb, C, ldc);
#endif
  using Map = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> c(C, n, k, Eigen::OuterStride<>(ldc));
  c.noalias() = Map(A, n, m, Eigen::OuterStride<>(lda)) * Map(B, m, k, Eigen::OuterStride<>(ldb));
}

void transpose_product(long n, long k, const double* A, long lda, const double* x, double* y) {
#ifdef VBI_X86_DISPATCH
  const core::SimdLevel level = core::simd_level();
  if (level >= core::SimdLevel::avx512)
    return transpose_product_with<Avx512Lanes>(n, k, A, lda, x, y);
  if (level >= core::SimdLevel::avx2) return transpose_product_with<Avx2Lanes>(n, k, A, lda, x, y);
#endif
  using Map = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  Eigen::Map<Eigen::VectorXd>(y, k).noalias() =
      Map(A, n, k, Eigen::OuterStride<>(lda)).transpose() * Eigen::Map<const Eigen::VectorXd>(x, n);
}

void subtract_product(long n, long k, const double* A, long lda, const double* c, double* w) {
#ifdef VBI_X86_DISPATCH
  const core::SimdLevel level = core::simd_level();
  if (level >= core::SimdLevel::avx512)
    return subtract_product_with<Avx512Lanes>(n, k, A, lda, c, w);
  if (level >= core::SimdLevel::avx2) return subtract_product_with<Avx2Lanes>(n, k, A, lda, c, w);
#endif
  using Map = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  Eigen::Map<Eigen::VectorXd>(w, n).noalias() -=
      Map(A, n, k, Eigen::OuterStride<>(lda)) * Eigen::Map<const Eigen::VectorXd>(c, k);
}

void transpose_product_reference(long n, long k, const double* A, long lda, const double* x,
                                 double* y) {
  const long nb = n - n % 8;
  for (long j = 0; j < k; ++j) {
    const double* a = A + j * lda;
    double lanes[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (long i = 0; i < nb; ++i) lanes[i % 8] = std::fma(a[i], x[i], lanes[i % 8]);
    y[j] = finish_dot(lanes, nb, n, a, x);
  }
}

void subtract_product_reference(long n, long k, const double* A, long lda, const double* c,
                                double* w) {
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < k; ++j) w[i] = std::fma(-A[i + j * lda], c[j], w[i]);
}

// The plain loop for tests: C = A B entry by entry, summed over i in order.
void multiply_reference(long n, long m, long k, const double* A, long lda, const double* B,
                        long ldb, double* C, long ldc) {
  multiply_rows(0, n, m, k, A, lda, B, ldb, C, ldc);
}

void symmetric_product(long n, const int* outer, const int* inner, const double* value,
                       const double* x, double* y) {
  long i = 0;
  for (; i + 4 <= n; i += 4) {
    const int p0 = outer[i], p1 = outer[i + 1], p2 = outer[i + 2], p3 = outer[i + 3],
              p4 = outer[i + 4];
    const int common = std::min({p1 - p0, p2 - p1, p3 - p2, p4 - p3});
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (int t = 0; t < common; ++t) {
      s0 += value[p0 + t] * x[inner[p0 + t]];
      s1 += value[p1 + t] * x[inner[p1 + t]];
      s2 += value[p2 + t] * x[inner[p2 + t]];
      s3 += value[p3 + t] * x[inner[p3 + t]];
    }
    for (int p = p0 + common; p < p1; ++p) s0 += value[p] * x[inner[p]];
    for (int p = p1 + common; p < p2; ++p) s1 += value[p] * x[inner[p]];
    for (int p = p2 + common; p < p3; ++p) s2 += value[p] * x[inner[p]];
    for (int p = p3 + common; p < p4; ++p) s3 += value[p] * x[inner[p]];
    y[i] = 0.0 + s0;
    y[i + 1] = 0.0 + s1;
    y[i + 2] = 0.0 + s2;
    y[i + 3] = 0.0 + s3;
  }
  for (; i < n; ++i) {
    double s = 0.0;
    for (int p = outer[i]; p < outer[i + 1]; ++p) s += value[p] * x[inner[p]];
    y[i] = 0.0 + s;
  }
}

void symmetric_products(long n, long k, const int* outer, const int* inner, const double* value,
                        const double* X, long ldx, double* Y, long ldy) {
  long c = 0;
  for (; c + 4 <= k; c += 4) {
    const double *x0 = X + c * ldx, *x1 = x0 + ldx, *x2 = x1 + ldx, *x3 = x2 + ldx;
    double *y0 = Y + c * ldy, *y1 = y0 + ldy, *y2 = y1 + ldy, *y3 = y2 + ldy;
    for (long i = 0; i < n; ++i) {
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
      for (int p = outer[i]; p < outer[i + 1]; ++p) {
        const double v = value[p];
        const int r = inner[p];
        s0 += v * x0[r];
        s1 += v * x1[r];
        s2 += v * x2[r];
        s3 += v * x3[r];
      }
      y0[i] = 0.0 + s0;
      y1[i] = 0.0 + s1;
      y2[i] = 0.0 + s2;
      y3[i] = 0.0 + s3;
    }
  }
  for (; c < k; ++c) symmetric_product(n, outer, inner, value, X + c * ldx, Y + c * ldy);
}

}  // namespace vbi::linsolve::kernels
