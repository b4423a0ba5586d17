#include "envelope_kernels.h"

#include "vbi/core/simd.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define VBI_X86_DISPATCH 1
#endif

namespace vbi::simulation::kernels {

namespace {

// t[4 p + q] += sum_{m >= from} a_p[m] b_q[m]: one 4 x 4 tile.
[[gnu::always_inline]] inline void tile_body(int n, const float* const* a, const float* const* b,
                                             float* t, int from) {
  for (int m = from; m < n; ++m)
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q) t[4 * p + q] += a[p][m] * b[q][m];
}

void tile_default(int n, const float* const* a, const float* const* b, float* t) {
  for (int k = 0; k < 16; ++k) t[k] = 0.0f;
  tile_body(n, a, b, t, 0);
}

#ifdef VBI_X86_DISPATCH
// Sixteen floats per register, sixteen accumulators, eight loads per sixteen FMAs; the
// remainder of the modes through masked loads (zeros beyond n).
[[gnu::target("avx512f,avx2,fma")]] void tile_avx512(int n, const float* const* a,
                                                     const float* const* b, float* t) {
  __m512 acc[16];
  for (auto& x : acc) x = _mm512_setzero_ps();
  for (int m = 0; m < n; m += 16) {
    const __mmask16 k =
        m + 16 <= n ? static_cast<__mmask16>(0xFFFF) : static_cast<__mmask16>((1u << (n - m)) - 1u);
    const __m512 b0 = _mm512_maskz_loadu_ps(k, b[0] + m), b1 = _mm512_maskz_loadu_ps(k, b[1] + m);
    const __m512 b2 = _mm512_maskz_loadu_ps(k, b[2] + m), b3 = _mm512_maskz_loadu_ps(k, b[3] + m);
    for (int p = 0; p < 4; ++p) {
      const __m512 x = _mm512_maskz_loadu_ps(k, a[p] + m);
      acc[4 * p] = _mm512_fmadd_ps(x, b0, acc[4 * p]);
      acc[4 * p + 1] = _mm512_fmadd_ps(x, b1, acc[4 * p + 1]);
      acc[4 * p + 2] = _mm512_fmadd_ps(x, b2, acc[4 * p + 2]);
      acc[4 * p + 3] = _mm512_fmadd_ps(x, b3, acc[4 * p + 3]);
    }
  }
  // Through memory: GCC 12's reduce/extract intrinsics warn inside a target function.
  for (int k = 0; k < 16; ++k) {
    alignas(64) float v[16];
    _mm512_store_ps(v, acc[k]);
    float s = 0.0f;
    for (int i = 0; i < 8; ++i) s += v[i] + v[i + 8];
    t[k] = s;
  }
}

// Eight floats per register; two rows of the tile per pass so that the eight accumulators,
// two row and four column registers fit the sixteen.
[[gnu::target("avx2,fma")]] void tile_avx2(int n, const float* const* a, const float* const* b,
                                           float* t) {
  const int vec_end = n - n % 8;
  for (int p0 = 0; p0 < 4; p0 += 2) {
    __m256 acc[8];
    for (auto& x : acc) x = _mm256_setzero_ps();
    for (int m = 0; m < vec_end; m += 8) {
      const __m256 x0 = _mm256_loadu_ps(a[p0] + m), x1 = _mm256_loadu_ps(a[p0 + 1] + m);
      for (int q = 0; q < 4; ++q) {
        const __m256 y = _mm256_loadu_ps(b[q] + m);
        acc[q] = _mm256_fmadd_ps(x0, y, acc[q]);
        acc[4 + q] = _mm256_fmadd_ps(x1, y, acc[4 + q]);
      }
    }
    for (int k = 0; k < 8; ++k) {
      alignas(32) float v[8];
      _mm256_store_ps(v, acc[k]);
      t[4 * p0 + k] = ((v[0] + v[4]) + (v[1] + v[5])) + ((v[2] + v[6]) + (v[3] + v[7]));
    }
  }
  tile_body(n, a, b, t, vec_end);
}

#endif

int level() { return static_cast<int>(core::simd_level()); }

}  // namespace

void rows_dot_columns(int n, int rows, const float* R, long ldr, int cols, const float* Q, long ldq,
                      const float* zeros, double* out, long ldo) {
  [[maybe_unused]] const int l = level();
  for (int i0 = 0; i0 < rows; i0 += 4)
    for (int j0 = 0; j0 < cols; j0 += 4) {
      const float *a[4], *b[4];
      for (int k = 0; k < 4; ++k) {
        a[k] = i0 + k < rows ? R + (i0 + k) * ldr : zeros;
        b[k] = j0 + k < cols ? Q + (j0 + k) * ldq : zeros;
      }
      float t[16];
#ifdef VBI_X86_DISPATCH
      if (l == 2)
        tile_avx512(n, a, b, t);
      else if (l == 1)
        tile_avx2(n, a, b, t);
      else
#endif
        tile_default(n, a, b, t);
      for (int p = 0; p < 4 && i0 + p < rows; ++p)
        for (int q = 0; q < 4 && j0 + q < cols; ++q)
          out[(j0 + q) * ldo + (i0 + p)] = static_cast<double>(t[4 * p + q]);
    }
}

}  // namespace vbi::simulation::kernels
