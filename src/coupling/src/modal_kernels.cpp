#include "modal_kernels.h"

#include "vbi/core/simd.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define VBI_X86_DISPATCH 1
#endif

namespace vbi::coupling::kernels {

namespace {

// The multi-row sweeps go over the modes in chunks of kChunk (a multiple of every variant's
// block, 16 modes): a chunk of d, v and a (6 KB) stays in L1 while every row's coefficients
// stream past it, instead of being evicted by one row's 44 KB of coefficients and read again
// from L2 for the next row. Rows are taken kGroup at a time (their running sums on the stack).
constexpr int kChunk = 256;
constexpr int kGroup = 16;

// Portable bodies: always inlined into both the baseline and the AVX2 wrappers, so the
// compiler vectorises each for its own instruction set.

// One row's Horner values and sums over [from, to), carried in acc[0..3] (U.d, U.v, U.a,
// slope.d).
[[gnu::always_inline]] inline void horner_range_body(const double* c0, const double* c1,
                                                     const double* c2, const double* c3, double s,
                                                     const double* d, const double* v,
                                                     const double* a, double* u, double* acc,
                                                     int from, int to) {
  double sd = acc[0], sv = acc[1], sa = acc[2], sl = acc[3];
  for (int m = from; m < to; ++m) {
    const double x = c0[m] + s * (c1[m] + s * (c2[m] + s * c3[m]));
    const double slope = c1[m] + s * (2.0 * c2[m] + (3.0 * s) * c3[m]);
    u[m] = x;
    sd += x * d[m];
    sv += x * v[m];
    sa += x * a[m];
    sl += slope * d[m];
  }
  acc[0] = sd;
  acc[1] = sv;
  acc[2] = sa;
  acc[3] = sl;
}

// The sums of [from, n) formed on their own, then added to dots[0..3]: the tail of a
// vector sweep (the same order of sums as a separate scalar pass).
[[gnu::always_inline]] inline void horner_dots_body(int n, const double* c0, const double* c1,
                                                    const double* c2, const double* c3, double s,
                                                    const double* d, const double* v,
                                                    const double* a, double* u, double* dots,
                                                    int from) {
  double acc[4] = {0, 0, 0, 0};
  horner_range_body(c0, c1, c2, c3, s, d, v, a, u, acc, from, n);
  for (int q = 0; q < 4; ++q) dots[q] += acc[q];
}

[[gnu::always_inline]] inline void load_free_body(int n, const double* dinv, const double* c,
                                                  const double* k, const double* d, const double* v,
                                                  double* a0) {
  for (int m = 0; m < n; ++m) a0[m] = -dinv[m] * (c[m] * v[m] + k[m] * d[m]);
}

[[gnu::always_inline]] inline void subtract_body(int n, int nc, const double* U, long ld,
                                                 const double* w, const double* dinv,
                                                 const double* a0, double* out, int from) {
  // One pass over the modes, every channel's row read at the same index: the rows stream
  // from cache once and `out` is written once.
  for (int m = from; m < n; ++m) {
    double load = 0.0;
    for (int i = 0; i < nc; ++i) load += w[i] * U[i * ld + m];
    out[m] = a0[m] - dinv[m] * load;
  }
}

// t[4 p + q] += sum_{m >= from} dinv[m] a_p[m] b_q[m] (one 4 x 4 tile of the Gram matrix).
[[gnu::always_inline]] inline void gram_tile_body(int n, const double* const* a,
                                                  const double* const* b, const double* dinv,
                                                  double* t, int from) {
  for (int m = from; m < n; ++m)
    for (int p = 0; p < 4; ++p) {
      const double x = dinv[m] * a[p][m];
      for (int q = 0; q < 4; ++q) t[4 * p + q] += x * b[q][m];
    }
}

void gram_tile_default(int n, const double* const* a, const double* const* b, const double* dinv,
                       double* t) {
  for (int k = 0; k < 16; ++k) t[k] = 0.0;
  gram_tile_body(n, a, b, dinv, t, 0);
}

[[gnu::always_inline]] inline void cubic_rows_body(int n, int nterms, const double* const* rows,
                                                   const double* c, double* out, long ld,
                                                   int from) {
  for (int m = from; m < n; ++m)
    for (int p = 0; p < 4; ++p) {
      double x = out[p * ld + m];
      for (int k = 0; k < nterms; ++k) x += c[4 * k + p] * rows[k][m];
      out[p * ld + m] = x;
    }
}

void cubic_rows_default(int n, int nterms, const double* const* rows, const double* c, double* out,
                        long ld) {
  cubic_rows_body(n, nterms, rows, c, out, ld, 0);
}

// Every row's four sums carried from chunk to chunk in row order, so each row's sums are
// the single-row loop's, term for term.
void horner_dots_many_default(int n, int count, const HornerRow* rows, const double* d,
                              const double* v, const double* a) {
  for (int g = 0; g < count; g += kGroup) {
    const int rows_here = count - g < kGroup ? count - g : kGroup;
    double acc[kGroup][4];
    for (int r = 0; r < rows_here; ++r) acc[r][0] = acc[r][1] = acc[r][2] = acc[r][3] = 0.0;
    for (int m0 = 0; m0 < n; m0 += kChunk) {
      const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
      for (int r = 0; r < rows_here; ++r) {
        const HornerRow& row = rows[g + r];
        horner_range_body(row.c[0], row.c[1], row.c[2], row.c[3], row.s, d, v, a, row.u, acc[r], m0,
                          m1);
      }
    }
    for (int r = 0; r < rows_here; ++r)
      for (int k = 0; k < 4; ++k) rows[g + r].dots[k] = 0.0 + acc[r][k];
  }
}
void load_free_default(int n, const double* dinv, const double* c, const double* k, const double* d,
                       const double* v, double* a0) {
  load_free_body(n, dinv, c, k, d, v, a0);
}
void subtract_default(int n, int nc, const double* U, long ld, const double* w, const double* dinv,
                      const double* a0, double* out) {
  subtract_body(n, nc, U, ld, w, dinv, a0, out, 0);
}

#ifdef VBI_X86_DISPATCH
[[gnu::target("avx2,fma")]] double hsum(__m256d x) {
  const __m128d lo = _mm256_castpd256_pd128(x), hi = _mm256_extractf128_pd(x, 1);
  const __m128d p = _mm_add_pd(lo, hi);
  return _mm_cvtsd_f64(_mm_add_sd(p, _mm_unpackhi_pd(p, p)));
}

// Four modes per lane group, two groups per iteration (independent FMA chains hide latency).
// Each row's eight lane sums are carried from chunk to chunk; the last chunk's remainder
// (< 8 modes) goes through the portable body, as the single-row loop did.
[[gnu::target("avx2,fma")]] void horner_dots_many_avx2(int n, int count, const HornerRow* rows,
                                                       const double* d, const double* v,
                                                       const double* a) {
  for (int g = 0; g < count; g += kGroup) {
    const int rows_here = count - g < kGroup ? count - g : kGroup;
    __m256d acc[kGroup][8];
    for (int r = 0; r < rows_here; ++r)
      for (auto& x : acc[r]) x = _mm256_setzero_pd();
    int tail = 0;  // first mode of the remainder
    for (int m0 = 0; m0 < n; m0 += kChunk) {
      const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
      for (int r = 0; r < rows_here; ++r) {
        const HornerRow& row = rows[g + r];
        const double *c0 = row.c[0], *c1 = row.c[1], *c2 = row.c[2], *c3 = row.c[3];
        double* u = row.u;
        const __m256d S = _mm256_set1_pd(row.s), S2 = _mm256_set1_pd(2.0),
                      S3 = _mm256_set1_pd(3.0 * row.s);
        __m256d ad0 = acc[r][0], av0 = acc[r][1], aa0 = acc[r][2], al0 = acc[r][3], ad1 = acc[r][4],
                av1 = acc[r][5], aa1 = acc[r][6], al1 = acc[r][7];
        int m = m0;
        for (; m + 8 <= m1; m += 8) {
          const __m256d k30 = _mm256_loadu_pd(c3 + m), k31 = _mm256_loadu_pd(c3 + m + 4);
          const __m256d k20 = _mm256_loadu_pd(c2 + m), k21 = _mm256_loadu_pd(c2 + m + 4);
          const __m256d k10 = _mm256_loadu_pd(c1 + m), k11 = _mm256_loadu_pd(c1 + m + 4);
          __m256d x0 = _mm256_fmadd_pd(k30, S, k20);
          __m256d x1 = _mm256_fmadd_pd(k31, S, k21);
          // dU/ds = C1 + s (2 C2 + 3 s C3)
          __m256d g0 = _mm256_fmadd_pd(k30, S3, _mm256_mul_pd(S2, k20));
          __m256d g1 = _mm256_fmadd_pd(k31, S3, _mm256_mul_pd(S2, k21));
          x0 = _mm256_fmadd_pd(x0, S, k10);
          x1 = _mm256_fmadd_pd(x1, S, k11);
          g0 = _mm256_fmadd_pd(g0, S, k10);
          g1 = _mm256_fmadd_pd(g1, S, k11);
          x0 = _mm256_fmadd_pd(x0, S, _mm256_loadu_pd(c0 + m));
          x1 = _mm256_fmadd_pd(x1, S, _mm256_loadu_pd(c0 + m + 4));
          _mm256_storeu_pd(u + m, x0);
          _mm256_storeu_pd(u + m + 4, x1);
          const __m256d d0 = _mm256_loadu_pd(d + m), d1 = _mm256_loadu_pd(d + m + 4);
          ad0 = _mm256_fmadd_pd(x0, d0, ad0);
          ad1 = _mm256_fmadd_pd(x1, d1, ad1);
          al0 = _mm256_fmadd_pd(g0, d0, al0);
          al1 = _mm256_fmadd_pd(g1, d1, al1);
          av0 = _mm256_fmadd_pd(x0, _mm256_loadu_pd(v + m), av0);
          av1 = _mm256_fmadd_pd(x1, _mm256_loadu_pd(v + m + 4), av1);
          aa0 = _mm256_fmadd_pd(x0, _mm256_loadu_pd(a + m), aa0);
          aa1 = _mm256_fmadd_pd(x1, _mm256_loadu_pd(a + m + 4), aa1);
        }
        tail = m;
        acc[r][0] = ad0, acc[r][1] = av0, acc[r][2] = aa0, acc[r][3] = al0;
        acc[r][4] = ad1, acc[r][5] = av1, acc[r][6] = aa1, acc[r][7] = al1;
      }
    }
    for (int r = 0; r < rows_here; ++r) {
      const HornerRow& row = rows[g + r];
      double* dots = row.dots;
      dots[0] = hsum(_mm256_add_pd(acc[r][0], acc[r][4]));
      dots[1] = hsum(_mm256_add_pd(acc[r][1], acc[r][5]));
      dots[2] = hsum(_mm256_add_pd(acc[r][2], acc[r][6]));
      dots[3] = hsum(_mm256_add_pd(acc[r][3], acc[r][7]));
      horner_dots_body(n, row.c[0], row.c[1], row.c[2], row.c[3], row.s, d, v, a, row.u, dots,
                       tail);
    }
  }
}
[[gnu::target("avx2,fma")]] void load_free_avx2(int n, const double* dinv, const double* c,
                                                const double* k, const double* d, const double* v,
                                                double* a0) {
  load_free_body(n, dinv, c, k, d, v, a0);
}
// Four modes at a time over every channel's row: `out` is written once, each row read once.
[[gnu::target("avx2,fma")]] void subtract_avx2(int n, int nc, const double* U, long ld,
                                               const double* w, const double* dinv,
                                               const double* a0, double* out) {
  int m = 0;
  for (; m + 8 <= n; m += 8) {
    __m256d l0 = _mm256_setzero_pd(), l1 = l0;
    for (int i = 0; i < nc; ++i) {
      const __m256d wi = _mm256_set1_pd(w[i]);
      const double* row = U + i * ld + m;
      l0 = _mm256_fmadd_pd(wi, _mm256_loadu_pd(row), l0);
      l1 = _mm256_fmadd_pd(wi, _mm256_loadu_pd(row + 4), l1);
    }
    _mm256_storeu_pd(out + m,
                     _mm256_fnmadd_pd(_mm256_loadu_pd(dinv + m), l0, _mm256_loadu_pd(a0 + m)));
    _mm256_storeu_pd(out + m + 4, _mm256_fnmadd_pd(_mm256_loadu_pd(dinv + m + 4), l1,
                                                   _mm256_loadu_pd(a0 + m + 4)));
  }
  subtract_body(n, nc, U, ld, w, dinv, a0, out, m);
}

// AVX-512F: eight modes per register, 32 registers, so two lane groups of every chain fit
// with room to spare; the remainder (< 16 modes) goes through the portable body.
#define VBI_AVX512 gnu::target("avx512f,avx2,fma")
// Through memory: GCC 12's _mm512_reduce_add_pd and _mm512_extractf64x4_pd warn
// (-Wuninitialized on their _mm256_undefined_pd) inside a target function.
[[VBI_AVX512]] double hsum512(__m512d x) {
  alignas(64) double t[8];
  _mm512_store_pd(t, x);
  return ((t[0] + t[4]) + (t[1] + t[5])) + ((t[2] + t[6]) + (t[3] + t[7]));
}
// Nine operations per eight modes instead of ten: the four products C_p.d give both U.d =
// sum s^p C_p.d and the slope's (dU/ds).d = sum p s^(p-1) C_p.d, so the slope row is never
// formed; U itself (Horner) is still stored for the load pass and dotted with v and a. The
// remainder of the modes (in the last chunk) goes through masked loads (zeros beyond n).
// Each row's twelve lane sums are carried from chunk to chunk.
[[VBI_AVX512]] void horner_dots_many_avx512(int n, int count, const HornerRow* rows,
                                            const double* d, const double* v, const double* a) {
  for (int g = 0; g < count; g += kGroup) {
    const int rows_here = count - g < kGroup ? count - g : kGroup;
    __m512d acc[kGroup][12];
    for (int r = 0; r < rows_here; ++r)
      for (auto& x : acc[r]) x = _mm512_setzero_pd();
    for (int m0 = 0; m0 < n; m0 += kChunk) {
      const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
      for (int r = 0; r < rows_here; ++r) {
        const HornerRow& row = rows[g + r];
        const double *c0 = row.c[0], *c1 = row.c[1], *c2 = row.c[2], *c3 = row.c[3];
        double* u = row.u;
        const __m512d S = _mm512_set1_pd(row.s);
        __m512d p0 = acc[r][0], p1 = acc[r][1], p2 = acc[r][2], p3 = acc[r][3], pv = acc[r][4],
                pa = acc[r][5];
        __m512d q0 = acc[r][6], q1 = acc[r][7], q2 = acc[r][8], q3 = acc[r][9], qv = acc[r][10],
                qa = acc[r][11];
        int m = m0;
        for (; m + 16 <= m1; m += 16) {
          const __m512d k30 = _mm512_loadu_pd(c3 + m), k31 = _mm512_loadu_pd(c3 + m + 8);
          const __m512d k20 = _mm512_loadu_pd(c2 + m), k21 = _mm512_loadu_pd(c2 + m + 8);
          const __m512d k10 = _mm512_loadu_pd(c1 + m), k11 = _mm512_loadu_pd(c1 + m + 8);
          const __m512d k00 = _mm512_loadu_pd(c0 + m), k01 = _mm512_loadu_pd(c0 + m + 8);
          const __m512d d0 = _mm512_loadu_pd(d + m), d1 = _mm512_loadu_pd(d + m + 8);
          __m512d x0 = _mm512_fmadd_pd(k30, S, k20), x1 = _mm512_fmadd_pd(k31, S, k21);
          x0 = _mm512_fmadd_pd(x0, S, k10);
          x1 = _mm512_fmadd_pd(x1, S, k11);
          x0 = _mm512_fmadd_pd(x0, S, k00);
          x1 = _mm512_fmadd_pd(x1, S, k01);
          _mm512_storeu_pd(u + m, x0);
          _mm512_storeu_pd(u + m + 8, x1);
          p0 = _mm512_fmadd_pd(k00, d0, p0);
          q0 = _mm512_fmadd_pd(k01, d1, q0);
          p1 = _mm512_fmadd_pd(k10, d0, p1);
          q1 = _mm512_fmadd_pd(k11, d1, q1);
          p2 = _mm512_fmadd_pd(k20, d0, p2);
          q2 = _mm512_fmadd_pd(k21, d1, q2);
          p3 = _mm512_fmadd_pd(k30, d0, p3);
          q3 = _mm512_fmadd_pd(k31, d1, q3);
          pv = _mm512_fmadd_pd(x0, _mm512_loadu_pd(v + m), pv);
          qv = _mm512_fmadd_pd(x1, _mm512_loadu_pd(v + m + 8), qv);
          pa = _mm512_fmadd_pd(x0, _mm512_loadu_pd(a + m), pa);
          qa = _mm512_fmadd_pd(x1, _mm512_loadu_pd(a + m + 8), qa);
        }
        for (; m < m1; m += 8) {  // only in the last chunk: fewer than 16 modes left
          const __mmask8 k = m + 8 <= n ? static_cast<__mmask8>(0xFF)
                                        : static_cast<__mmask8>((1u << (n - m)) - 1u);
          const __m512d k3 = _mm512_maskz_loadu_pd(k, c3 + m),
                        k2 = _mm512_maskz_loadu_pd(k, c2 + m);
          const __m512d k1 = _mm512_maskz_loadu_pd(k, c1 + m),
                        k0 = _mm512_maskz_loadu_pd(k, c0 + m);
          const __m512d d0 = _mm512_maskz_loadu_pd(k, d + m);
          __m512d x = _mm512_fmadd_pd(k3, S, k2);
          x = _mm512_fmadd_pd(x, S, k1);
          x = _mm512_fmadd_pd(x, S, k0);
          _mm512_mask_storeu_pd(u + m, k, x);
          p0 = _mm512_fmadd_pd(k0, d0, p0);
          p1 = _mm512_fmadd_pd(k1, d0, p1);
          p2 = _mm512_fmadd_pd(k2, d0, p2);
          p3 = _mm512_fmadd_pd(k3, d0, p3);
          pv = _mm512_fmadd_pd(x, _mm512_maskz_loadu_pd(k, v + m), pv);
          pa = _mm512_fmadd_pd(x, _mm512_maskz_loadu_pd(k, a + m), pa);
        }
        acc[r][0] = p0, acc[r][1] = p1, acc[r][2] = p2, acc[r][3] = p3, acc[r][4] = pv;
        acc[r][5] = pa, acc[r][6] = q0, acc[r][7] = q1, acc[r][8] = q2, acc[r][9] = q3;
        acc[r][10] = qv, acc[r][11] = qa;
      }
    }
    for (int r = 0; r < rows_here; ++r) {
      const HornerRow& row = rows[g + r];
      const double s = row.s;
      double* dots = row.dots;
      const double e0 = hsum512(_mm512_add_pd(acc[r][0], acc[r][6]));
      const double e1 = hsum512(_mm512_add_pd(acc[r][1], acc[r][7]));
      const double e2 = hsum512(_mm512_add_pd(acc[r][2], acc[r][8]));
      const double e3 = hsum512(_mm512_add_pd(acc[r][3], acc[r][9]));
      dots[0] = e0 + s * (e1 + s * (e2 + s * e3));
      dots[1] = hsum512(_mm512_add_pd(acc[r][4], acc[r][10]));
      dots[2] = hsum512(_mm512_add_pd(acc[r][5], acc[r][11]));
      dots[3] = e1 + s * (2.0 * e2 + (3.0 * s) * e3);
    }
  }
}
// One chunk [m0, m1) of T members' sums from the stored U and the coefficients, in two
// passes: the first halves of the 16-mode blocks (and the last chunk's 8-mode remainder)
// into the sums p (acc[t][0..5]), then the second halves into q (acc[t][6..11]): each lane
// sum takes its products in the order of the single-member loop. One pass holds the T
// members' six sums of its half in registers and loads the coefficients and U once for all
// of them.
template <int T>
[[VBI_AVX512, gnu::always_inline]] inline void shared_tile(
    int n, int m0, int m1, const double* const* c, const double* u, const double* const* d,
    const double* const* v, const double* const* a, __m512d* const* acc) {
  for (int h = 0; h < 2; ++h) {
    __m512d sum[T][6];
    for (int t = 0; t < T; ++t)
      for (int q = 0; q < 6; ++q) sum[t][q] = acc[t][6 * h + q];
    int m = m0;
    for (; m + 16 <= m1; m += 16) {
      const int o = m + 8 * h;
      const __m512d k0 = _mm512_loadu_pd(c[0] + o), k1 = _mm512_loadu_pd(c[1] + o);
      const __m512d k2 = _mm512_loadu_pd(c[2] + o), k3 = _mm512_loadu_pd(c[3] + o);
      const __m512d x = _mm512_loadu_pd(u + o);
      for (int t = 0; t < T; ++t) {
        const __m512d dd = _mm512_loadu_pd(d[t] + o);
        sum[t][0] = _mm512_fmadd_pd(k0, dd, sum[t][0]);
        sum[t][1] = _mm512_fmadd_pd(k1, dd, sum[t][1]);
        sum[t][2] = _mm512_fmadd_pd(k2, dd, sum[t][2]);
        sum[t][3] = _mm512_fmadd_pd(k3, dd, sum[t][3]);
        sum[t][4] = _mm512_fmadd_pd(x, _mm512_loadu_pd(v[t] + o), sum[t][4]);
        sum[t][5] = _mm512_fmadd_pd(x, _mm512_loadu_pd(a[t] + o), sum[t][5]);
      }
    }
    for (; h == 0 && m < m1; m += 8) {  // only in the last chunk: fewer than 16 modes left
      const __mmask8 k =
          m + 8 <= n ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << (n - m)) - 1u);
      const __m512d k0 = _mm512_maskz_loadu_pd(k, c[0] + m),
                    k1 = _mm512_maskz_loadu_pd(k, c[1] + m);
      const __m512d k2 = _mm512_maskz_loadu_pd(k, c[2] + m),
                    k3 = _mm512_maskz_loadu_pd(k, c[3] + m);
      const __m512d x = _mm512_maskz_loadu_pd(k, u + m);
      for (int t = 0; t < T; ++t) {
        const __m512d dd = _mm512_maskz_loadu_pd(k, d[t] + m);
        sum[t][0] = _mm512_fmadd_pd(k0, dd, sum[t][0]);
        sum[t][1] = _mm512_fmadd_pd(k1, dd, sum[t][1]);
        sum[t][2] = _mm512_fmadd_pd(k2, dd, sum[t][2]);
        sum[t][3] = _mm512_fmadd_pd(k3, dd, sum[t][3]);
        sum[t][4] = _mm512_fmadd_pd(x, _mm512_maskz_loadu_pd(k, v[t] + m), sum[t][4]);
        sum[t][5] = _mm512_fmadd_pd(x, _mm512_maskz_loadu_pd(k, a[t] + m), sum[t][5]);
      }
    }
    for (int t = 0; t < T; ++t)
      for (int q = 0; q < 6; ++q) acc[t][6 * h + q] = sum[t][q];
  }
}

// horner_dots_many_avx512's loop for several members at once: per chunk and row, U is
// evaluated and stored once, then each member's twelve lane sums are updated from the stored
// U and the coefficients (the products and their order are those of the single-member loop,
// lane by lane: the 16-mode blocks' halves into p and q, the last chunk's 8-mode remainder into
// p). Per member and 16 modes that is twelve FMAs instead of eighteen. The (row, member) sums
// live on the stack, kSlots of them at a time.
[[VBI_AVX512]] void horner_dots_shared_avx512(int n, int count, const HornerRow* rows, int members,
                                              const double* const* d, const double* const* v,
                                              const double* const* a, double* dots) {
  constexpr int kSlots = 32;  // 24 KB of sums
  const int group = kSlots / members;
  for (int g = 0; g < count; g += group) {
    const int rows_here = count - g < group ? count - g : group;
    __m512d acc[kSlots][12];
    for (int slot = 0; slot < rows_here * members; ++slot)
      for (auto& x : acc[slot]) x = _mm512_setzero_pd();
    for (int m0 = 0; m0 < n; m0 += kChunk) {
      const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
      for (int r = 0; r < rows_here; ++r) {
        const HornerRow& row = rows[g + r];
        const double *c0 = row.c[0], *c1 = row.c[1], *c2 = row.c[2], *c3 = row.c[3];
        double* u = row.u;
        const __m512d S = _mm512_set1_pd(row.s);
        int m = m0;
        for (; m + 16 <= m1; m += 16) {
          __m512d x0 = _mm512_fmadd_pd(_mm512_loadu_pd(c3 + m), S, _mm512_loadu_pd(c2 + m));
          __m512d x1 = _mm512_fmadd_pd(_mm512_loadu_pd(c3 + m + 8), S, _mm512_loadu_pd(c2 + m + 8));
          x0 = _mm512_fmadd_pd(x0, S, _mm512_loadu_pd(c1 + m));
          x1 = _mm512_fmadd_pd(x1, S, _mm512_loadu_pd(c1 + m + 8));
          _mm512_storeu_pd(u + m, _mm512_fmadd_pd(x0, S, _mm512_loadu_pd(c0 + m)));
          _mm512_storeu_pd(u + m + 8, _mm512_fmadd_pd(x1, S, _mm512_loadu_pd(c0 + m + 8)));
        }
        for (; m < m1; m += 8) {
          const __mmask8 k = m + 8 <= n ? static_cast<__mmask8>(0xFF)
                                        : static_cast<__mmask8>((1u << (n - m)) - 1u);
          __m512d x = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(k, c3 + m), S,
                                      _mm512_maskz_loadu_pd(k, c2 + m));
          x = _mm512_fmadd_pd(x, S, _mm512_maskz_loadu_pd(k, c1 + m));
          x = _mm512_fmadd_pd(x, S, _mm512_maskz_loadu_pd(k, c0 + m));
          _mm512_mask_storeu_pd(u + m, k, x);
        }
        // The members three at a time (their eighteen sums of one half in registers).
        const double* const c[4] = {c0, c1, c2, c3};
        for (int j = 0; j < members; j += 3) {
          __m512d* A[3] = {acc[r * members + j], nullptr, nullptr};
          const int tile = members - j < 3 ? members - j : 3;
          for (int t = 1; t < tile; ++t) A[t] = acc[r * members + j + t];
          if (tile == 3)
            shared_tile<3>(n, m0, m1, c, u, d + j, v + j, a + j, A);
          else if (tile == 2)
            shared_tile<2>(n, m0, m1, c, u, d + j, v + j, a + j, A);
          else
            shared_tile<1>(n, m0, m1, c, u, d + j, v + j, a + j, A);
        }
      }
    }
    for (int r = 0; r < rows_here; ++r) {
      const double s = rows[g + r].s;
      for (int j = 0; j < members; ++j) {
        const __m512d* A = acc[r * members + j];
        double* out = dots + 4 * ((g + r) * members + j);
        const double e0 = hsum512(_mm512_add_pd(A[0], A[6]));
        const double e1 = hsum512(_mm512_add_pd(A[1], A[7]));
        const double e2 = hsum512(_mm512_add_pd(A[2], A[8]));
        const double e3 = hsum512(_mm512_add_pd(A[3], A[9]));
        out[0] = e0 + s * (e1 + s * (e2 + s * e3));
        out[1] = hsum512(_mm512_add_pd(A[4], A[10]));
        out[2] = hsum512(_mm512_add_pd(A[5], A[11]));
        out[3] = e1 + s * (2.0 * e2 + (3.0 * s) * e3);
      }
    }
  }
}
[[VBI_AVX512]] void load_free_avx512(int n, const double* dinv, const double* c, const double* k,
                                     const double* d, const double* v, double* a0) {
  load_free_body(n, dinv, c, k, d, v, a0);
}
[[VBI_AVX512]] void subtract_avx512(int n, int nc, const double* U, long ld, const double* w,
                                    const double* dinv, const double* a0, double* out) {
  int m = 0;
  for (; m + 16 <= n; m += 16) {
    __m512d l0 = _mm512_setzero_pd(), l1 = l0;
    for (int i = 0; i < nc; ++i) {
      const __m512d wi = _mm512_set1_pd(w[i]);
      const double* row = U + i * ld + m;
      l0 = _mm512_fmadd_pd(wi, _mm512_loadu_pd(row), l0);
      l1 = _mm512_fmadd_pd(wi, _mm512_loadu_pd(row + 8), l1);
    }
    _mm512_storeu_pd(out + m,
                     _mm512_fnmadd_pd(_mm512_loadu_pd(dinv + m), l0, _mm512_loadu_pd(a0 + m)));
    _mm512_storeu_pd(out + m + 8, _mm512_fnmadd_pd(_mm512_loadu_pd(dinv + m + 8), l1,
                                                   _mm512_loadu_pd(a0 + m + 8)));
  }
  subtract_body(n, nc, U, ld, w, dinv, a0, out, m);
}
// subtract_avx512's loop for up to T members at once: each channel's 16 modes of U loaded
// once and weighted into every member's two sums (the same sums, in channel order, as the
// single-member loop); the remainder through the portable body, member by member.
template <int T>
[[VBI_AVX512, gnu::always_inline]] inline void subtract_tile(int n, int nc, const double* U,
                                                             long ld, const double* const* w,
                                                             const double* dinv,
                                                             const double* const* a0,
                                                             double* const* out) {
  int m = 0;
  for (; m + 16 <= n; m += 16) {
    __m512d l0[T], l1[T];
    for (int t = 0; t < T; ++t) l0[t] = l1[t] = _mm512_setzero_pd();
    for (int i = 0; i < nc; ++i) {
      const double* row = U + i * ld + m;
      const __m512d r0 = _mm512_loadu_pd(row), r1 = _mm512_loadu_pd(row + 8);
      for (int t = 0; t < T; ++t) {
        const __m512d wi = _mm512_set1_pd(w[t][i]);
        l0[t] = _mm512_fmadd_pd(wi, r0, l0[t]);
        l1[t] = _mm512_fmadd_pd(wi, r1, l1[t]);
      }
    }
    const __m512d g0 = _mm512_loadu_pd(dinv + m), g1 = _mm512_loadu_pd(dinv + m + 8);
    for (int t = 0; t < T; ++t) {
      _mm512_storeu_pd(out[t] + m, _mm512_fnmadd_pd(g0, l0[t], _mm512_loadu_pd(a0[t] + m)));
      _mm512_storeu_pd(out[t] + m + 8, _mm512_fnmadd_pd(g1, l1[t], _mm512_loadu_pd(a0[t] + m + 8)));
    }
  }
  for (int t = 0; t < T; ++t) subtract_body(n, nc, U, ld, w[t], dinv, a0[t], out[t], m);
}
[[VBI_AVX512]] void subtract_shared_avx512(int n, int nc, const double* U, long ld, int members,
                                           const double* const* w, const double* dinv,
                                           const double* const* a0, double* const* out) {
  int k = 0;
  for (; k + 6 <= members; k += 6) subtract_tile<6>(n, nc, U, ld, w + k, dinv, a0 + k, out + k);
  switch (members - k) {
    case 5:
      subtract_tile<5>(n, nc, U, ld, w + k, dinv, a0 + k, out + k);
      break;
    case 4:
      subtract_tile<4>(n, nc, U, ld, w + k, dinv, a0 + k, out + k);
      break;
    case 3:
      subtract_tile<3>(n, nc, U, ld, w + k, dinv, a0 + k, out + k);
      break;
    case 2:
      subtract_tile<2>(n, nc, U, ld, w + k, dinv, a0 + k, out + k);
      break;
    case 1:
      subtract_tile<1>(n, nc, U, ld, w + k, dinv, a0 + k, out + k);
      break;
    default:
      break;
  }
}

// Sixteen accumulators, nine loads and four multiplies per sixteen FMAs.
[[VBI_AVX512]] void gram_tile_avx512(int n, const double* const* a, const double* const* b,
                                     const double* dinv, double* t) {
  __m512d acc[16];
  for (auto& x : acc) x = _mm512_setzero_pd();
  const int vec_end = n - n % 8;
  for (int m = 0; m < vec_end; m += 8) {
    const __m512d w = _mm512_loadu_pd(dinv + m);
    const __m512d b0 = _mm512_loadu_pd(b[0] + m), b1 = _mm512_loadu_pd(b[1] + m);
    const __m512d b2 = _mm512_loadu_pd(b[2] + m), b3 = _mm512_loadu_pd(b[3] + m);
    for (int p = 0; p < 4; ++p) {
      const __m512d x = _mm512_mul_pd(w, _mm512_loadu_pd(a[p] + m));
      acc[4 * p] = _mm512_fmadd_pd(x, b0, acc[4 * p]);
      acc[4 * p + 1] = _mm512_fmadd_pd(x, b1, acc[4 * p + 1]);
      acc[4 * p + 2] = _mm512_fmadd_pd(x, b2, acc[4 * p + 2]);
      acc[4 * p + 3] = _mm512_fmadd_pd(x, b3, acc[4 * p + 3]);
    }
  }
  for (int k = 0; k < 16; ++k) t[k] = hsum512(acc[k]);
  gram_tile_body(n, a, b, dinv, t, vec_end);
}

// Sixteen modes per pass: eight accumulators, each coefficient broadcast once for two loads.
[[VBI_AVX512]] void cubic_rows_avx512(int n, int nterms, const double* const* rows, const double* c,
                                      double* out, long ld) {
  int m = 0;
  for (; m + 16 <= n; m += 16) {
    __m512d x[8];
    for (int p = 0; p < 4; ++p) {
      x[2 * p] = _mm512_loadu_pd(out + p * ld + m);
      x[2 * p + 1] = _mm512_loadu_pd(out + p * ld + m + 8);
    }
    for (int k = 0; k < nterms; ++k) {
      const __m512d r0 = _mm512_loadu_pd(rows[k] + m), r1 = _mm512_loadu_pd(rows[k] + m + 8);
      for (int p = 0; p < 4; ++p) {
        const __m512d w = _mm512_set1_pd(c[4 * k + p]);
        x[2 * p] = _mm512_fmadd_pd(w, r0, x[2 * p]);
        x[2 * p + 1] = _mm512_fmadd_pd(w, r1, x[2 * p + 1]);
      }
    }
    for (int p = 0; p < 4; ++p) {
      _mm512_storeu_pd(out + p * ld + m, x[2 * p]);
      _mm512_storeu_pd(out + p * ld + m + 8, x[2 * p + 1]);
    }
  }
  cubic_rows_body(n, nterms, rows, c, out, ld, m);
}
#undef VBI_AVX512

[[gnu::target("avx2,fma")]] void cubic_rows_avx2(int n, int nterms, const double* const* rows,
                                                 const double* c, double* out, long ld) {
  int m = 0;
  for (; m + 8 <= n; m += 8) {
    __m256d x[8];
    for (int p = 0; p < 4; ++p) {
      x[2 * p] = _mm256_loadu_pd(out + p * ld + m);
      x[2 * p + 1] = _mm256_loadu_pd(out + p * ld + m + 4);
    }
    for (int k = 0; k < nterms; ++k) {
      const __m256d r0 = _mm256_loadu_pd(rows[k] + m), r1 = _mm256_loadu_pd(rows[k] + m + 4);
      for (int p = 0; p < 4; ++p) {
        const __m256d w = _mm256_set1_pd(c[4 * k + p]);
        x[2 * p] = _mm256_fmadd_pd(w, r0, x[2 * p]);
        x[2 * p + 1] = _mm256_fmadd_pd(w, r1, x[2 * p + 1]);
      }
    }
    for (int p = 0; p < 4; ++p) {
      _mm256_storeu_pd(out + p * ld + m, x[2 * p]);
      _mm256_storeu_pd(out + p * ld + m + 4, x[2 * p + 1]);
    }
  }
  cubic_rows_body(n, nterms, rows, c, out, ld, m);
}

[[gnu::target("avx2,fma")]] void gram_tile_avx2(int n, const double* const* a,
                                                const double* const* b, const double* dinv,
                                                double* t) {
  // Sixteen accumulators fill the sixteen registers: two rows of the tile per pass.
  const int vec_end = n - n % 4;
  for (int p0 = 0; p0 < 4; p0 += 2) {
    __m256d acc[8];
    for (auto& x : acc) x = _mm256_setzero_pd();
    for (int m = 0; m < vec_end; m += 4) {
      const __m256d w = _mm256_loadu_pd(dinv + m);
      const __m256d x0 = _mm256_mul_pd(w, _mm256_loadu_pd(a[p0] + m));
      const __m256d x1 = _mm256_mul_pd(w, _mm256_loadu_pd(a[p0 + 1] + m));
      for (int q = 0; q < 4; ++q) {
        const __m256d y = _mm256_loadu_pd(b[q] + m);
        acc[q] = _mm256_fmadd_pd(x0, y, acc[q]);
        acc[4 + q] = _mm256_fmadd_pd(x1, y, acc[4 + q]);
      }
    }
    for (int q = 0; q < 4; ++q) {
      t[4 * p0 + q] = hsum(acc[q]);
      t[4 * (p0 + 1) + q] = hsum(acc[4 + q]);
    }
  }
  gram_tile_body(n, a, b, dinv, t, vec_end);
}

#endif

bool avx2() { return core::simd_level() >= core::SimdLevel::avx2; }
bool avx512() { return core::simd_level() >= core::SimdLevel::avx512; }

}  // namespace

void horner_dots_many(int n, int count, const HornerRow* rows, const double* d, const double* v,
                      const double* a) {
#ifdef VBI_X86_DISPATCH
  if (avx512()) return horner_dots_many_avx512(n, count, rows, d, v, a);
  if (avx2()) return horner_dots_many_avx2(n, count, rows, d, v, a);
#endif
  horner_dots_many_default(n, count, rows, d, v, a);
}

void horner_dots_shared(int n, int count, const HornerRow* rows, int members,
                        const double* const* d, const double* const* v, const double* const* a,
                        double* dots) {
  if (members <= 0) return;
#ifdef VBI_X86_DISPATCH
  if (avx512() && members <= 32)
    return horner_dots_shared_avx512(n, count, rows, members, d, v, a, dots);
#endif
  // Elsewhere member by member: U evaluated again each time, to the same bits.
  for (int g = 0; g < count; g += kGroup) {
    const int rows_here = count - g < kGroup ? count - g : kGroup;
    HornerRow own[kGroup];
    for (int j = 0; j < members; ++j) {
      for (int r = 0; r < rows_here; ++r) {
        own[r] = rows[g + r];
        own[r].dots = dots + 4 * ((g + r) * members + j);
      }
      horner_dots_many(n, rows_here, own, d[j], v[j], a[j]);
    }
  }
}

void horner_dots(int n, const double* c0, const double* c1, const double* c2, const double* c3,
                 double s, const double* d, const double* v, const double* a, double* u,
                 double* dots) {
  const HornerRow row{{c0, c1, c2, c3}, s, u, dots};
  horner_dots_many(n, 1, &row, d, v, a);
}

void load_free_acceleration(int n, const double* dinv, const double* c, const double* k,
                            const double* d, const double* v, double* a0) {
#ifdef VBI_X86_DISPATCH
  if (avx512()) return load_free_avx512(n, dinv, c, k, d, v, a0);
  if (avx2()) return load_free_avx2(n, dinv, c, k, d, v, a0);
#endif
  load_free_default(n, dinv, c, k, d, v, a0);
}

void subtract_channel_loads(int n, int nc, const double* U, long ld, const double* w,
                            const double* dinv, const double* a0, double* out) {
#ifdef VBI_X86_DISPATCH
  if (avx512()) return subtract_avx512(n, nc, U, ld, w, dinv, a0, out);
  if (avx2()) return subtract_avx2(n, nc, U, ld, w, dinv, a0, out);
#endif
  subtract_default(n, nc, U, ld, w, dinv, a0, out);
}

void subtract_channel_loads_shared(int n, int nc, const double* U, long ld, int members,
                                   const double* const* w, const double* dinv,
                                   const double* const* a0, double* const* out) {
#ifdef VBI_X86_DISPATCH
  if (avx512()) return subtract_shared_avx512(n, nc, U, ld, members, w, dinv, a0, out);
#endif
  for (int k = 0; k < members; ++k) subtract_channel_loads(n, nc, U, ld, w[k], dinv, a0[k], out[k]);
}

void weighted_block(int n, const double* const* a, const double* const* b, const double* dinv,
                    double* t) {
#ifdef VBI_X86_DISPATCH
  if (avx512()) return gram_tile_avx512(n, a, b, dinv, t);
  if (avx2()) return gram_tile_avx2(n, a, b, dinv, t);
#endif
  gram_tile_default(n, a, b, dinv, t);
}

void add_cubic_rows(int n, int nterms, const double* const* rows, const double* c, double* out,
                    long ld) {
#ifdef VBI_X86_DISPATCH
  if (avx512()) return cubic_rows_avx512(n, nterms, rows, c, out, ld);
  if (avx2()) return cubic_rows_avx2(n, nterms, rows, c, out, ld);
#endif
  cubic_rows_default(n, nterms, rows, c, out, ld);
}

}  // namespace vbi::coupling::kernels
