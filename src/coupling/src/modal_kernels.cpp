#include "modal_kernels.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define VBI_X86_DISPATCH 1
#endif

namespace vbi::coupling::kernels {

namespace {

// Portable bodies: always inlined into both the baseline and the AVX2 wrappers, so the
// compiler vectorises each for its own instruction set.
[[gnu::always_inline]] inline void horner_dots_body(int n, const double* c0, const double* c1,
                                                    const double* c2, const double* c3, double s,
                                                    const double* d, const double* v,
                                                    const double* a, double* u, double* dots,
                                                    int from) {
  double sd = 0, sv = 0, sa = 0, sl = 0;
  for (int m = from; m < n; ++m) {
    const double x = c0[m] + s * (c1[m] + s * (c2[m] + s * c3[m]));
    const double slope = c1[m] + s * (2.0 * c2[m] + (3.0 * s) * c3[m]);
    u[m] = x;
    sd += x * d[m];
    sv += x * v[m];
    sa += x * a[m];
    sl += slope * d[m];
  }
  dots[0] += sd;
  dots[1] += sv;
  dots[2] += sa;
  dots[3] += sl;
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

void horner_dots_default(int n, const double* c0, const double* c1, const double* c2,
                         const double* c3, double s, const double* d, const double* v,
                         const double* a, double* u, double* dots) {
  dots[0] = dots[1] = dots[2] = dots[3] = 0.0;
  horner_dots_body(n, c0, c1, c2, c3, s, d, v, a, u, dots, 0);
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
[[gnu::target("avx2,fma")]] void horner_dots_avx2(int n, const double* c0, const double* c1,
                                                  const double* c2, const double* c3, double s,
                                                  const double* d, const double* v, const double* a,
                                                  double* u, double* dots) {
  const __m256d S = _mm256_set1_pd(s), S2 = _mm256_set1_pd(2.0), S3 = _mm256_set1_pd(3.0 * s);
  __m256d ad0 = _mm256_setzero_pd(), av0 = ad0, aa0 = ad0, al0 = ad0, ad1 = ad0, av1 = ad0,
          aa1 = ad0, al1 = ad0;
  int m = 0;
  for (; m + 8 <= n; m += 8) {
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
  dots[0] = hsum(_mm256_add_pd(ad0, ad1));
  dots[1] = hsum(_mm256_add_pd(av0, av1));
  dots[2] = hsum(_mm256_add_pd(aa0, aa1));
  dots[3] = hsum(_mm256_add_pd(al0, al1));
  horner_dots_body(n, c0, c1, c2, c3, s, d, v, a, u, dots, m);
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

bool detect_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
#else
bool detect_avx2() { return false; }
#endif

// Decided once (a function-local static: thread-safe initialisation, no mutable state).
bool avx2() {
  static const bool yes = detect_avx2();
  return yes;
}

}  // namespace

bool using_avx2() { return avx2(); }

void horner_dots(int n, const double* c0, const double* c1, const double* c2, const double* c3,
                 double s, const double* d, const double* v, const double* a, double* u,
                 double* dots) {
#ifdef VBI_X86_DISPATCH
  if (avx2()) return horner_dots_avx2(n, c0, c1, c2, c3, s, d, v, a, u, dots);
#endif
  horner_dots_default(n, c0, c1, c2, c3, s, d, v, a, u, dots);
}

void load_free_acceleration(int n, const double* dinv, const double* c, const double* k,
                            const double* d, const double* v, double* a0) {
#ifdef VBI_X86_DISPATCH
  if (avx2()) return load_free_avx2(n, dinv, c, k, d, v, a0);
#endif
  load_free_default(n, dinv, c, k, d, v, a0);
}

void subtract_channel_loads(int n, int nc, const double* U, long ld, const double* w,
                            const double* dinv, const double* a0, double* out) {
#ifdef VBI_X86_DISPATCH
  if (avx2()) return subtract_avx2(n, nc, U, ld, w, dinv, a0, out);
#endif
  subtract_default(n, nc, U, ld, w, dinv, a0, out);
}

}  // namespace vbi::coupling::kernels
