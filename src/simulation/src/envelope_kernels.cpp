#include "envelope_kernels.h"

#include <algorithm>
#include <cmath>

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

// The extremes of one step's sixteen stations (lambdas do not inherit the target). The
// zero-masked forms with every lane set: the plain min/max intrinsics read an undefined
// register, which GCC 12 warns about inside a target function.
[[gnu::target("avx512f,avx2,fma"), gnu::always_inline]] inline void take(__m512 sum, __m512& lo,
                                                                         __m512& hi, __m512& ab) {
  const auto all = static_cast<__mmask16>(0xFFFF);
  lo = _mm512_maskz_min_ps(all, lo, sum);
  hi = _mm512_maskz_max_ps(all, hi, sum);
  const __m512i magnitude = _mm512_set1_epi32(0x7FFFFFFF);
  ab = _mm512_maskz_max_ps(
      all, ab, _mm512_castsi512_ps(_mm512_and_epi32(_mm512_castps_si512(sum), magnitude)));
}

// Sixteen stations per register: lane l of `sum` is station i0 + l. The two chains per pass
// are the tile kernel's lanes p and p + 8 (modes p, p + 16, ... and p + 8, p + 24, ...).
// Four steps per pass share each load of the rows; the extremes stay in registers.
[[gnu::target("avx512f,avx2,fma")]] void extremes_avx512(int n, int rows, const float* Rt, long ldt,
                                                         int cols, const float* Q, long ldq,
                                                         float* lo_out, float* hi_out,
                                                         float* abs_out) {
  for (int i0 = 0; i0 < rows; i0 += 16) {
    const int left = rows - i0;
    const auto k =
        left >= 16 ? static_cast<__mmask16>(0xFFFF) : static_cast<__mmask16>((1u << left) - 1u);
    const float* r = Rt + i0;
    __m512 lo = _mm512_maskz_loadu_ps(k, lo_out + i0), hi = _mm512_maskz_loadu_ps(k, hi_out + i0),
           ab = _mm512_maskz_loadu_ps(k, abs_out + i0);
    int j = 0;
    for (; j + 4 <= cols; j += 4) {
      const float* q = Q + j * ldq;
      __m512 sum[4];
      for (auto& x : sum) x = _mm512_setzero_ps();
      for (int p = 0; p < 8; ++p) {
        __m512 a[4], b[4];
        for (int c = 0; c < 4; ++c) a[c] = b[c] = _mm512_setzero_ps();
        for (int m = p; m < n; m += 16) {
          const __m512 x = _mm512_loadu_ps(r + m * ldt);
          for (int c = 0; c < 4; ++c)
            a[c] = _mm512_fmadd_ps(x, _mm512_set1_ps(q[c * ldq + m]), a[c]);
        }
        for (int m = p + 8; m < n; m += 16) {
          const __m512 x = _mm512_loadu_ps(r + m * ldt);
          for (int c = 0; c < 4; ++c)
            b[c] = _mm512_fmadd_ps(x, _mm512_set1_ps(q[c * ldq + m]), b[c]);
        }
        for (int c = 0; c < 4; ++c) sum[c] = _mm512_add_ps(sum[c], _mm512_add_ps(a[c], b[c]));
      }
      for (int c = 0; c < 4; ++c) take(sum[c], lo, hi, ab);
    }
    for (; j < cols; ++j) {
      const float* q = Q + j * ldq;
      __m512 sum = _mm512_setzero_ps();
      for (int p = 0; p < 8; ++p) {
        __m512 a = _mm512_setzero_ps(), b = _mm512_setzero_ps();
        for (int m = p; m < n; m += 16)
          a = _mm512_fmadd_ps(_mm512_loadu_ps(r + m * ldt), _mm512_set1_ps(q[m]), a);
        for (int m = p + 8; m < n; m += 16)
          b = _mm512_fmadd_ps(_mm512_loadu_ps(r + m * ldt), _mm512_set1_ps(q[m]), b);
        sum = _mm512_add_ps(sum, _mm512_add_ps(a, b));
      }
      take(sum, lo, hi, ab);
    }
    _mm512_mask_storeu_ps(lo_out + i0, k, lo);
    _mm512_mask_storeu_ps(hi_out + i0, k, hi);
    _mm512_mask_storeu_ps(abs_out + i0, k, ab);
  }
}

#endif

// The same sums one station at a time.
float station_sum(int n, const float* Rt, long ldt, const float* q) {
  float sum = 0.0f;
  for (int p = 0; p < 8; ++p) {
    float a = 0.0f, b = 0.0f;
    for (int m = p; m < n; m += 16) a = std::fma(Rt[m * ldt], q[m], a);
    for (int m = p + 8; m < n; m += 16) b = std::fma(Rt[m * ldt], q[m], b);
    sum += a + b;
  }
  return sum;
}

void extremes_scalar(int n, int rows, const float* Rt, long ldt, int cols, const float* Q, long ldq,
                     float* lo, float* hi, float* ab) {
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) {
      const float s = station_sum(n, Rt + i, ldt, Q + j * ldq);
      lo[i] = std::min(lo[i], s);
      hi[i] = std::max(hi[i], s);
      ab[i] = std::max(ab[i], std::abs(s));
    }
}

int level() { return static_cast<int>(core::simd_level()); }

void probe_products_default(int n, int probes, const double* R, long ldr, const double* d,
                            const double* v, const double* a, double* wd, double* wv, double* wa) {
  for (int p = 0; p < probes; ++p) {
    const double* r = R + p * ldr;
    double sd = 0.0, sv = 0.0, sa = 0.0;
    for (int m = 0; m < n; ++m) {
      sd += r[m] * d[m];
      sv += r[m] * v[m];
      sa += r[m] * a[m];
    }
    wd[p] = sd, wv[p] = sv, wa[p] = sa;
  }
}

#ifdef VBI_X86_DISPATCH
[[gnu::target("avx512f,avx2,fma")]] void probe_products_avx512(int n, int probes, const double* R,
                                                               long ldr, const double* d,
                                                               const double* v, const double* a,
                                                               double* wd, double* wv, double* wa) {
  for (int p = 0; p < probes; ++p) {
    const double* r = R + p * ldr;
    // Two sums per quantity, so that consecutive blocks do not wait on one another.
    __m512d s[2][3];
    for (auto& h : s)
      for (auto& x : h) x = _mm512_setzero_pd();
    int m = 0;
    for (; m + 16 <= n; m += 16)
      for (int h = 0; h < 2; ++h) {
        const int o = m + 8 * h;
        const __m512d x = _mm512_loadu_pd(r + o);
        s[h][0] = _mm512_fmadd_pd(x, _mm512_loadu_pd(d + o), s[h][0]);
        s[h][1] = _mm512_fmadd_pd(x, _mm512_loadu_pd(v + o), s[h][1]);
        s[h][2] = _mm512_fmadd_pd(x, _mm512_loadu_pd(a + o), s[h][2]);
      }
    for (; m < n; m += 8) {
      const auto k = static_cast<__mmask8>(m + 8 <= n ? 0xFF : (1u << (n - m)) - 1u);
      const __m512d x = _mm512_maskz_loadu_pd(k, r + m);
      s[0][0] = _mm512_fmadd_pd(x, _mm512_maskz_loadu_pd(k, d + m), s[0][0]);
      s[0][1] = _mm512_fmadd_pd(x, _mm512_maskz_loadu_pd(k, v + m), s[0][1]);
      s[0][2] = _mm512_fmadd_pd(x, _mm512_maskz_loadu_pd(k, a + m), s[0][2]);
    }
    double* const out[3] = {wd, wv, wa};
    for (int q = 0; q < 3; ++q) {
      alignas(64) double t[8];
      _mm512_store_pd(t, _mm512_add_pd(s[0][q], s[1][q]));
      out[q][p] = ((t[0] + t[4]) + (t[1] + t[5])) + ((t[2] + t[6]) + (t[3] + t[7]));
    }
  }
}

[[gnu::target("avx2,fma")]] void probe_products_avx2(int n, int probes, const double* R, long ldr,
                                                     const double* d, const double* v,
                                                     const double* a, double* wd, double* wv,
                                                     double* wa) {
  for (int p = 0; p < probes; ++p) {
    const double* r = R + p * ldr;
    __m256d s[2][3];
    for (auto& h : s)
      for (auto& x : h) x = _mm256_setzero_pd();
    int m = 0;
    for (; m + 8 <= n; m += 8)
      for (int h = 0; h < 2; ++h) {
        const int o = m + 4 * h;
        const __m256d x = _mm256_loadu_pd(r + o);
        s[h][0] = _mm256_fmadd_pd(x, _mm256_loadu_pd(d + o), s[h][0]);
        s[h][1] = _mm256_fmadd_pd(x, _mm256_loadu_pd(v + o), s[h][1]);
        s[h][2] = _mm256_fmadd_pd(x, _mm256_loadu_pd(a + o), s[h][2]);
      }
    double tail[3] = {0.0, 0.0, 0.0};
    for (; m < n; ++m) {
      tail[0] = __builtin_fma(r[m], d[m], tail[0]);
      tail[1] = __builtin_fma(r[m], v[m], tail[1]);
      tail[2] = __builtin_fma(r[m], a[m], tail[2]);
    }
    double* const out[3] = {wd, wv, wa};
    for (int q = 0; q < 3; ++q) {
      alignas(32) double t[4];
      _mm256_store_pd(t, _mm256_add_pd(s[0][q], s[1][q]));
      out[q][p] = ((t[0] + t[2]) + (t[1] + t[3])) + tail[q];
    }
  }
}
#endif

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

bool stations_kernel_applies(int n) {
  // Past a few chunks of sixteen modes the tiles' reduction is a small share of their work,
  // and they read the rows once per four steps instead of once per step.
  return level() == 2 && n <= 64;
}

void station_extremes(int n, int rows, const float* Rt, long ldt, int cols, const float* Q,
                      long ldq, float* lo, float* hi, float* abs) {
#ifdef VBI_X86_DISPATCH
  if (level() == 2) {
    extremes_avx512(n, rows, Rt, ldt, cols, Q, ldq, lo, hi, abs);
    return;
  }
#endif
  extremes_scalar(n, rows, Rt, ldt, cols, Q, ldq, lo, hi, abs);
}

void probe_products(int n, int probes, const double* R, long ldr, const double* d, const double* v,
                    const double* a, double* wd, double* wv, double* wa) {
#ifdef VBI_X86_DISPATCH
  if (level() == 2) return probe_products_avx512(n, probes, R, ldr, d, v, a, wd, wv, wa);
  if (level() == 1) return probe_products_avx2(n, probes, R, ldr, d, v, a, wd, wv, wa);
#endif
  probe_products_default(n, probes, R, ldr, d, v, a, wd, wv, wa);
}

}  // namespace vbi::simulation::kernels
