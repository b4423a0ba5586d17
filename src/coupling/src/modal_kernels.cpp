#include "modal_kernels.h"

#include "avx512_common.h"
#include "vbi/core/simd.h"

namespace vbi::coupling::kernels {

namespace {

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

// a0 = -dinv (c v + k d) on the 8 modes at m (lanes of `in`, zeros elsewhere), with the
// operations GCC made of load_free_body's expression for this target (k d rounded, then
// c v + that in one FMA): both AVX-512 passes below use this, so they agree bit for bit
// whatever a compiler would contract.
[[VBI_AVX512, gnu::always_inline]] inline __m512d load_free_block(__mmask8 in, int m,
                                                                  const double* dinv,
                                                                  const double* c, const double* k,
                                                                  const double* d,
                                                                  const double* v) {
  const __m512d p = _mm512_fmadd_pd(
      _mm512_maskz_loadu_pd(in, c + m), _mm512_maskz_loadu_pd(in, v + m),
      _mm512_mul_pd(_mm512_maskz_loadu_pd(in, k + m), _mm512_maskz_loadu_pd(in, d + m)));
  // (-1) dinv is dinv with its sign flipped, zeros included, as the unary minus.
  const __m512d minus_dinv =
      _mm512_mul_pd(_mm512_set1_pd(-1.0), _mm512_maskz_loadu_pd(in, dinv + m));
  return _mm512_maskz_mov_pd(in, _mm512_mul_pd(minus_dinv, p));
}
[[VBI_AVX512]] void load_free_avx512(int n, const double* dinv, const double* c, const double* k,
                                     const double* d, const double* v, double* a0) {
  for (int m = 0; m < n; m += 8) {
    const __mmask8 in = lanes_below(m, n);
    _mm512_mask_storeu_pd(a0 + m, in, load_free_block(in, m, dinv, c, k, d, v));
  }
}
// The same a0 per member, and d, v and a0 into the MemberBlocks layout in the same pass.
[[VBI_AVX512]] void load_free_blocks_avx512(int n, const double* dinv, const double* c,
                                            const double* k, int members, const double* const* d,
                                            const double* const* v, double* const* a0, double* X) {
  const long stride = 24L * members;
  for (int t = 0; t < members; ++t) {
    double* x = X + 24 * t;
    for (int m = 0; m < n; m += 8, x += stride) {
      const __mmask8 in = lanes_below(m, n);
      const __m512d a = load_free_block(in, m, dinv, c, k, d[t], v[t]);
      _mm512_mask_storeu_pd(a0[t] + m, in, a);
      _mm512_store_pd(x, _mm512_maskz_loadu_pd(in, d[t] + m));
      _mm512_store_pd(x + 8, _mm512_maskz_loadu_pd(in, v[t] + m));
      _mm512_store_pd(x + 16, a);
    }
  }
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

void load_free_acceleration(int n, const double* dinv, const double* c, const double* k,
                            const double* d, const double* v, double* a0) {
#ifdef VBI_X86_DISPATCH
  if (avx512()) return load_free_avx512(n, dinv, c, k, d, v, a0);
  if (avx2()) return load_free_avx2(n, dinv, c, k, d, v, a0);
#endif
  load_free_default(n, dinv, c, k, d, v, a0);
}

bool member_blocks_apply(int members) {
#ifdef VBI_X86_DISPATCH
  return avx512() && members >= 2 && members <= kMaxBlockMembers;
#else
  (void)members;
  return false;
#endif
}

void load_free_blocks(int n, const double* dinv, const double* c, const double* k, int members,
                      const double* const* d, const double* const* v, double* const* a0,
                      double* X) {
#ifdef VBI_X86_DISPATCH
  if (avx512()) return load_free_blocks_avx512(n, dinv, c, k, members, d, v, a0, X);
#endif
  // Only the AVX-512 sweep reads the layout; elsewhere a0 as load_free_acceleration gives it.
  for (int t = 0; t < members; ++t) load_free_acceleration(n, dinv, c, k, d[t], v[t], a0[t]);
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
