#include "basis_kernels.h"

#include <Eigen/Core>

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

#ifdef VBI_X86_DISPATCH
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

// The plain loop for tests: C = A B entry by entry, summed over i in order.
void multiply_reference(long n, long m, long k, const double* A, long lda, const double* B,
                        long ldb, double* C, long ldc) {
  multiply_rows(0, n, m, k, A, lda, B, ldb, C, ldc);
}

}  // namespace vbi::linsolve::kernels
