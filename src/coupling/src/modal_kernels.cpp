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
  double sd = 0, sv = 0, sa = 0;
  for (int m = from; m < n; ++m) {
    const double x = c0[m] + s * (c1[m] + s * (c2[m] + s * c3[m]));
    u[m] = x;
    sd += x * d[m];
    sv += x * v[m];
    sa += x * a[m];
  }
  dots[0] += sd;
  dots[1] += sv;
  dots[2] += sa;
}

[[gnu::always_inline]] inline void load_free_body(int n, const double* dinv, const double* c,
                                                  const double* k, const double* d, const double* v,
                                                  double* a0) {
  for (int m = 0; m < n; ++m) a0[m] = -dinv[m] * (c[m] * v[m] + k[m] * d[m]);
}

[[gnu::always_inline]] inline void subtract_body(int n, int nc, const double* U, long ld,
                                                 const double* w, const double* dinv,
                                                 const double* a0, double* out) {
  // Column by column: each pass is a unit-stride axpy over an L1-resident vector.
  for (int m = 0; m < n; ++m) out[m] = 0.0;
  for (int i = 0; i < nc; ++i) {
    const double wi = w[i];
    if (wi == 0.0) continue;
    const double* col = U + i * ld;
    for (int m = 0; m < n; ++m) out[m] += wi * col[m];
  }
  for (int m = 0; m < n; ++m) out[m] = a0[m] - dinv[m] * out[m];
}

void horner_dots_default(int n, const double* c0, const double* c1, const double* c2,
                         const double* c3, double s, const double* d, const double* v,
                         const double* a, double* u, double* dots) {
  dots[0] = dots[1] = dots[2] = 0.0;
  horner_dots_body(n, c0, c1, c2, c3, s, d, v, a, u, dots, 0);
}
void load_free_default(int n, const double* dinv, const double* c, const double* k, const double* d,
                       const double* v, double* a0) {
  load_free_body(n, dinv, c, k, d, v, a0);
}
void subtract_default(int n, int nc, const double* U, long ld, const double* w, const double* dinv,
                      const double* a0, double* out) {
  subtract_body(n, nc, U, ld, w, dinv, a0, out);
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
  const __m256d S = _mm256_set1_pd(s);
  __m256d ad0 = _mm256_setzero_pd(), av0 = ad0, aa0 = ad0, ad1 = ad0, av1 = ad0, aa1 = ad0;
  int m = 0;
  for (; m + 8 <= n; m += 8) {
    __m256d x0 = _mm256_fmadd_pd(_mm256_loadu_pd(c3 + m), S, _mm256_loadu_pd(c2 + m));
    __m256d x1 = _mm256_fmadd_pd(_mm256_loadu_pd(c3 + m + 4), S, _mm256_loadu_pd(c2 + m + 4));
    x0 = _mm256_fmadd_pd(x0, S, _mm256_loadu_pd(c1 + m));
    x1 = _mm256_fmadd_pd(x1, S, _mm256_loadu_pd(c1 + m + 4));
    x0 = _mm256_fmadd_pd(x0, S, _mm256_loadu_pd(c0 + m));
    x1 = _mm256_fmadd_pd(x1, S, _mm256_loadu_pd(c0 + m + 4));
    _mm256_storeu_pd(u + m, x0);
    _mm256_storeu_pd(u + m + 4, x1);
    ad0 = _mm256_fmadd_pd(x0, _mm256_loadu_pd(d + m), ad0);
    ad1 = _mm256_fmadd_pd(x1, _mm256_loadu_pd(d + m + 4), ad1);
    av0 = _mm256_fmadd_pd(x0, _mm256_loadu_pd(v + m), av0);
    av1 = _mm256_fmadd_pd(x1, _mm256_loadu_pd(v + m + 4), av1);
    aa0 = _mm256_fmadd_pd(x0, _mm256_loadu_pd(a + m), aa0);
    aa1 = _mm256_fmadd_pd(x1, _mm256_loadu_pd(a + m + 4), aa1);
  }
  dots[0] = hsum(_mm256_add_pd(ad0, ad1));
  dots[1] = hsum(_mm256_add_pd(av0, av1));
  dots[2] = hsum(_mm256_add_pd(aa0, aa1));
  horner_dots_body(n, c0, c1, c2, c3, s, d, v, a, u, dots, m);
}
[[gnu::target("avx2,fma")]] void load_free_avx2(int n, const double* dinv, const double* c,
                                                const double* k, const double* d, const double* v,
                                                double* a0) {
  load_free_body(n, dinv, c, k, d, v, a0);
}
[[gnu::target("avx2,fma")]] void subtract_avx2(int n, int nc, const double* U, long ld,
                                               const double* w, const double* dinv,
                                               const double* a0, double* out) {
  subtract_body(n, nc, U, ld, w, dinv, a0, out);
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
