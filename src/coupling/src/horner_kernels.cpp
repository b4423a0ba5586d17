// The channels' rows U at the tyres and their products with the modal state (the hottest
// loop of the modal coupled step): horner_dots, horner_dots_many and horner_dots_shared of
// modal_kernels.h, for AVX-512F, AVX2+FMA and baseline x86-64.
//
// Every entry point goes through one sweep per instruction set, written for a lockstep
// group of members: per chunk of modes and row, U (and dU/ds when the slope is wanted) is
// evaluated once by Horner's rule, then each member's sums U.d, U.v, U.a (and dU/ds . d)
// take one FMA per mode each from the stored values. One member is the single run's case,
// so a member's dots are the same bits whatever the group size, and the single run's.
//
// Why the values and not the coefficients: the earlier form dotted the four coefficient
// vectors with d (U.d and the slope's product both follow from those four sums), six FMAs
// per mode and member. From the values it is four (U.d, dU/ds.d, U.v, U.a), three without
// convective damping, while U and dU/ds cost six operations per mode and row once for the
// whole group. On the built-in study (lockstep groups of five) this loop was 42 % of the
// integration's CPU before; bench_coupling's lockstep step went from 15.1-15.4 to 12.3-12.6 us
// per realisation and step (medians, side by side). A single run (one member, U formed in
// registers) pays 3-5 % more than before: 20.3-20.7 against 19.7-19.8 us.
#include <cstddef>

#include "modal_kernels.h"
#include "vbi/core/simd.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define VBI_X86_DISPATCH 1
#endif

namespace vbi::coupling::kernels {

namespace {

// Modes per chunk: one chunk of every member's d, v and a (6 KB per member) and of the rows'
// coefficients is swept for all rows before the next, so the members' vectors are read from
// L1/L2 rather than from further out once per row.
constexpr int kChunk = 256;
// (row, member) pairs whose running sums are kept (on the stack) through a whole sweep.
constexpr int kSlots = 32;

// Horner's rule for U and dU/ds at s over [from, to).
[[gnu::always_inline]] inline void rows_at(const HornerRow& row, double* g, int from, int to,
                                           bool slope) {
  const double s = row.s;
  const double *c0 = row.c[0], *c1 = row.c[1], *c2 = row.c[2], *c3 = row.c[3];
  for (int m = from; m < to; ++m) row.u[m] = c0[m] + s * (c1[m] + s * (c2[m] + s * c3[m]));
  if (slope)
    for (int m = from; m < to; ++m) g[m - from] = c1[m] + s * (2.0 * c2[m] + (3.0 * s) * c3[m]);
}

// ---- baseline: plain sums in mode order -------------------------------------------------

void sweep_default(int n, int count, const HornerRow* rows, int members, const double* const* d,
                   const double* const* v, const double* const* a, double* dots, bool slope) {
  double g[kChunk];
  for (int i = 0; i < 4 * count * members; ++i) dots[i] = 0.0;
  for (int m0 = 0; m0 < n; m0 += kChunk) {
    const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
    for (int r = 0; r < count; ++r) {
      rows_at(rows[r], g, m0, m1, slope);
      const double* u = rows[r].u;
      for (int k = 0; k < members; ++k) {
        double* out = dots + 4 * (r * members + k);
        double sd = out[0], sv = out[1], sa = out[2], sl = out[3];
        for (int m = m0; m < m1; ++m) {
          sd += u[m] * d[k][m];
          sv += u[m] * v[k][m];
          sa += u[m] * a[k][m];
        }
        if (slope)
          for (int m = m0; m < m1; ++m) sl += g[m - m0] * d[k][m];
        out[0] = sd, out[1] = sv, out[2] = sa, out[3] = sl;
      }
    }
  }
}

#ifdef VBI_X86_DISPATCH

// ---- AVX2 + FMA: 8-mode blocks in two 4-lane halves, the last chunk's rest scalar -------

[[gnu::target("avx2,fma")]] double hsum256(__m256d x) {
  const __m128d lo = _mm256_castpd256_pd128(x), hi = _mm256_extractf128_pd(x, 1);
  const __m128d p = _mm_add_pd(lo, hi);
  return _mm_cvtsd_f64(_mm_add_sd(p, _mm_unpackhi_pd(p, p)));
}

[[gnu::target("avx2,fma")]] void horner_avx2(const HornerRow& row, double* g, int from, int to,
                                             bool slope) {
  const __m256d S = _mm256_set1_pd(row.s), S2 = _mm256_set1_pd(2.0),
                S3 = _mm256_set1_pd(3.0 * row.s);
  const double *c0 = row.c[0], *c1 = row.c[1], *c2 = row.c[2], *c3 = row.c[3];
  int m = from;
  for (; m + 4 <= to; m += 4) {
    const __m256d k3 = _mm256_loadu_pd(c3 + m), k2 = _mm256_loadu_pd(c2 + m),
                  k1 = _mm256_loadu_pd(c1 + m);
    __m256d x = _mm256_fmadd_pd(k3, S, k2);
    x = _mm256_fmadd_pd(x, S, k1);
    _mm256_storeu_pd(row.u + m, _mm256_fmadd_pd(x, S, _mm256_loadu_pd(c0 + m)));
    if (slope) {
      const __m256d y = _mm256_fmadd_pd(k3, S3, _mm256_mul_pd(S2, k2));
      _mm256_storeu_pd(g + (m - from), _mm256_fmadd_pd(y, S, k1));
    }
  }
  rows_at(row, g + (m - from), m, to, slope);
}

// Sums of T members over the 8-mode blocks of [m0, m1): lanes 0-3 of a block into acc[t][q],
// lanes 4-7 into acc[t][4 + q]; returns the first mode not covered.
template <int T, bool Slope>
[[gnu::target("avx2,fma"), gnu::always_inline]] inline int tile_avx2(
    int m0, int m1, const double* u, const double* g, const double* const* d,
    const double* const* v, const double* const* a, __m256d* const* acc) {
  int m = m0;
  for (int h = 0; h < 2; ++h) {
    __m256d sum[T][4];
    for (int t = 0; t < T; ++t)
      for (int q = 0; q < 4; ++q) sum[t][q] = acc[t][4 * h + q];
    for (m = m0; m + 8 <= m1; m += 8) {
      const int o = m + 4 * h;
      const __m256d x = _mm256_loadu_pd(u + o);
      __m256d y = x;
      if constexpr (Slope) y = _mm256_loadu_pd(g + (o - m0));
      for (int t = 0; t < T; ++t) {
        const __m256d dd = _mm256_loadu_pd(d[t] + o);
        sum[t][0] = _mm256_fmadd_pd(x, dd, sum[t][0]);
        sum[t][1] = _mm256_fmadd_pd(x, _mm256_loadu_pd(v[t] + o), sum[t][1]);
        sum[t][2] = _mm256_fmadd_pd(x, _mm256_loadu_pd(a[t] + o), sum[t][2]);
        if constexpr (Slope) sum[t][3] = _mm256_fmadd_pd(y, dd, sum[t][3]);
      }
    }
    for (int t = 0; t < T; ++t)
      for (int q = 0; q < 4; ++q) acc[t][4 * h + q] = sum[t][q];
  }
  return m;
}

template <bool Slope>
[[gnu::target("avx2,fma")]] void sweep_avx2(int n, int count, const HornerRow* rows, int members,
                                            const double* const* d, const double* const* v,
                                            const double* const* a, double* dots) {
  constexpr int kTile = 3;
  alignas(32) double g[kChunk];
  for (int r0 = 0; r0 < count; r0 += kSlots / members) {
    const int rows_here = count - r0 < kSlots / members ? count - r0 : kSlots / members;
    __m256d acc[kSlots][8];
    double tail[kSlots][4];
    for (int i = 0; i < rows_here * members; ++i) {
      for (auto& x : acc[i]) x = _mm256_setzero_pd();
      for (double& x : tail[i]) x = 0.0;
    }
    for (int m0 = 0; m0 < n; m0 += kChunk) {
      const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
      for (int r = 0; r < rows_here; ++r) {
        const HornerRow& row = rows[r0 + r];
        horner_avx2(row, g, m0, m1, Slope);
        int rest = m1;
        for (int j = 0; j < members; j += kTile) {
          const int tile = members - j < kTile ? members - j : kTile;
          __m256d* A[kTile] = {acc[r * members + j], nullptr, nullptr};
          for (int t = 1; t < tile; ++t) A[t] = acc[r * members + j + t];
          if (tile == 3)
            rest = tile_avx2<3, Slope>(m0, m1, row.u, g, d + j, v + j, a + j, A);
          else if (tile == 2)
            rest = tile_avx2<2, Slope>(m0, m1, row.u, g, d + j, v + j, a + j, A);
          else
            rest = tile_avx2<1, Slope>(m0, m1, row.u, g, d + j, v + j, a + j, A);
        }
        // Fewer than 8 modes are left over only in the last chunk. Explicit FMAs: the
        // compiler's contraction of a plain a * b + c may differ between the two Slope
        // instances, and the three sums must not.
        for (int k = 0; k < members; ++k) {
          double* t = tail[r * members + k];
          for (int m = rest; m < m1; ++m) {
            t[0] = __builtin_fma(row.u[m], d[k][m], t[0]);
            t[1] = __builtin_fma(row.u[m], v[k][m], t[1]);
            t[2] = __builtin_fma(row.u[m], a[k][m], t[2]);
            if constexpr (Slope) t[3] = __builtin_fma(g[m - m0], d[k][m], t[3]);
          }
        }
      }
    }
    for (int i = 0; i < rows_here * members; ++i) {
      double* out = dots + 4 * (r0 * members + i);
      for (int q = 0; q < 4; ++q)
        out[q] = hsum256(_mm256_add_pd(acc[i][q], acc[i][4 + q])) + tail[i][q];
      if (!Slope) out[3] = 0.0;
    }
  }
}

// ---- AVX-512F: 16-mode blocks in two 8-lane halves, the last chunk's rest masked --------

#define VBI_AVX512 gnu::target("avx512f,avx2,fma")

// Through memory: GCC 12's _mm512_reduce_add_pd warns (-Wuninitialized) inside a target
// function.
[[VBI_AVX512]] double hsum512(__m512d x) {
  alignas(64) double t[8];
  _mm512_store_pd(t, x);
  return ((t[0] + t[4]) + (t[1] + t[5])) + ((t[2] + t[6]) + (t[3] + t[7]));
}

[[VBI_AVX512]] inline __mmask8 lanes_below(int m, int n) {
  return m + 8 <= n ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << (n - m)) - 1u);
}

// U (and dU/ds into g) over [from, to); the last 8-block masked (zeros beyond n).
[[VBI_AVX512]] void horner_avx512(const HornerRow& row, double* g, int from, int to, bool slope) {
  const __m512d S = _mm512_set1_pd(row.s), S2 = _mm512_set1_pd(2.0),
                S3 = _mm512_set1_pd(3.0 * row.s);
  const double *c0 = row.c[0], *c1 = row.c[1], *c2 = row.c[2], *c3 = row.c[3];
  for (int m = from; m < to; m += 8) {
    const __mmask8 k = lanes_below(m, to);
    const __m512d k3 = _mm512_maskz_loadu_pd(k, c3 + m), k2 = _mm512_maskz_loadu_pd(k, c2 + m),
                  k1 = _mm512_maskz_loadu_pd(k, c1 + m);
    __m512d x = _mm512_fmadd_pd(k3, S, k2);
    x = _mm512_fmadd_pd(x, S, k1);
    _mm512_mask_storeu_pd(row.u + m, k, _mm512_fmadd_pd(x, S, _mm512_maskz_loadu_pd(k, c0 + m)));
    if (slope) {
      const __m512d y = _mm512_fmadd_pd(k3, S3, _mm512_mul_pd(S2, k2));
      // Zero outside k (its coefficients were loaded as zeros), as the masked reads expect.
      _mm512_storeu_pd(g + (m - from), _mm512_fmadd_pd(y, S, k1));
    }
  }
}

// Eight values at p: all of them (Full, a whole block: a plain load the FMAs can take as
// their memory operand), or the lanes of k with zeros elsewhere.
template <bool Full>
[[VBI_AVX512, gnu::always_inline]] inline __m512d load8(__mmask8 k, const double* p) {
  if constexpr (Full)
    return _mm512_loadu_pd(p);
  else
    return _mm512_maskz_loadu_pd(k, p);
}

// One 8-mode block of T members' sums at o (lanes outside k read as zero).
template <int T, bool Slope, bool Full>
[[VBI_AVX512, gnu::always_inline]] inline void add_block(__m512d (&s)[T][4], __m512d x, __m512d y,
                                                         const double* const* d,
                                                         const double* const* v,
                                                         const double* const* a, int o,
                                                         __mmask8 k) {
  for (int t = 0; t < T; ++t) {
    const __m512d dd = load8<Full>(k, d[t] + o);
    s[t][0] = _mm512_fmadd_pd(x, dd, s[t][0]);
    s[t][1] = _mm512_fmadd_pd(x, load8<Full>(k, v[t] + o), s[t][1]);
    s[t][2] = _mm512_fmadd_pd(x, load8<Full>(k, a[t] + o), s[t][2]);
    if constexpr (Slope) s[t][3] = _mm512_fmadd_pd(y, dd, s[t][3]);
  }
}

// Sums of T members over [m0, m1): the first half of each 16-mode block (and the last
// chunk's 8-mode rest, masked) into acc[t][q], the second half into acc[t][4 + q]. Up to two
// members take both halves in one pass (their 16 sums fit the registers); more take one half
// per pass, reading U twice. Either way each lane sum adds the same products in the same
// order, so a member's sums do not depend on the tile it was in.
template <int T, bool Slope>
[[VBI_AVX512, gnu::always_inline]] inline void tile_avx512(int n, int m0, int m1, const double* u,
                                                           const double* g, const double* const* d,
                                                           const double* const* v,
                                                           const double* const* a,
                                                           __m512d* const* acc) {
  constexpr int kHalvesPerPass = T <= 2 ? 2 : 1;
  for (int h0 = 0; h0 < 2; h0 += kHalvesPerPass) {
    __m512d sum[kHalvesPerPass][T][4];
    for (int h = 0; h < kHalvesPerPass; ++h)
      for (int t = 0; t < T; ++t)
        for (int q = 0; q < 4; ++q) sum[h][t][q] = acc[t][4 * (h0 + h) + q];
    constexpr auto kAll = static_cast<__mmask8>(0xFF);
    int m = m0;
    for (; m + 16 <= m1; m += 16)
      for (int h = 0; h < kHalvesPerPass; ++h) {
        const int o = m + 8 * (h0 + h);
        const __m512d x = _mm512_loadu_pd(u + o);
        add_block<T, Slope, true>(sum[h], x, Slope ? _mm512_loadu_pd(g + (o - m0)) : x, d, v, a, o,
                                  kAll);
      }
    for (; h0 == 0 && m < m1; m += 8) {  // only in the last chunk: fewer than 16 modes left
      const __mmask8 k = lanes_below(m, n);
      const __m512d x = _mm512_maskz_loadu_pd(k, u + m);
      add_block<T, Slope, false>(sum[0], x, Slope ? _mm512_maskz_loadu_pd(k, g + (m - m0)) : x, d,
                                 v, a, m, k);
    }
    for (int h = 0; h < kHalvesPerPass; ++h)
      for (int t = 0; t < T; ++t)
        for (int q = 0; q < 4; ++q) acc[t][4 * (h0 + h) + q] = sum[h][t][q];
  }
}

// One 8-mode block of a single run at o: U (and dU/ds) by the operations of horner_avx512,
// stored, and dotted by add_block<1>.
template <bool Slope, bool Full>
[[VBI_AVX512, gnu::always_inline]] inline void fused_block(
    const HornerRow& row, __m512d S, __m512d S3, int o, __mmask8 k, __m512d (&sum)[1][4],
    const double* const* d, const double* const* v, const double* const* a) {
  const __m512d k3 = load8<Full>(k, row.c[3] + o), k2 = load8<Full>(k, row.c[2] + o),
                k1 = load8<Full>(k, row.c[1] + o);
  __m512d x = _mm512_fmadd_pd(k3, S, k2);
  x = _mm512_fmadd_pd(x, S, k1);
  x = _mm512_fmadd_pd(x, S, load8<Full>(k, row.c[0] + o));
  if constexpr (Full)
    _mm512_storeu_pd(row.u + o, x);
  else
    _mm512_mask_storeu_pd(row.u + o, k, x);
  __m512d y = x;
  if constexpr (Slope) {
    const __m512d t = _mm512_fmadd_pd(k3, S3, _mm512_mul_pd(_mm512_set1_pd(2.0), k2));
    y = _mm512_fmadd_pd(t, S, k1);  // zero outside k: its coefficients were loaded as zeros
  }
  add_block<1, Slope, Full>(sum, x, y, d, v, a, o, k);
}

// One member (a single run): U formed in registers and dotted in the same pass, with the
// products and sums of tile_avx512<1>, so the bits are a lockstep group member's.
template <bool Slope>
[[VBI_AVX512, gnu::always_inline]] inline void fused_avx512(int n, int m0, int m1,
                                                            const HornerRow& row, const double* d,
                                                            const double* v, const double* a,
                                                            __m512d* acc) {
  const __m512d S = _mm512_set1_pd(row.s), S3 = _mm512_set1_pd(3.0 * row.s);
  const double* const dp[1] = {d};
  const double* const vp[1] = {v};
  const double* const ap[1] = {a};
  __m512d sum[2][1][4];
  for (int h = 0; h < 2; ++h)
    for (int q = 0; q < 4; ++q) sum[h][0][q] = acc[4 * h + q];
  constexpr auto kAll = static_cast<__mmask8>(0xFF);
  int m = m0;
  for (; m + 16 <= m1; m += 16) {
    fused_block<Slope, true>(row, S, S3, m, kAll, sum[0], dp, vp, ap);
    fused_block<Slope, true>(row, S, S3, m + 8, kAll, sum[1], dp, vp, ap);
  }
  for (; m < m1; m += 8)
    fused_block<Slope, false>(row, S, S3, m, lanes_below(m, n), sum[0], dp, vp, ap);
  for (int h = 0; h < 2; ++h)
    for (int q = 0; q < 4; ++q) acc[4 * h + q] = sum[h][0][q];
}

template <bool Slope>
[[VBI_AVX512]] void sweep_avx512(int n, int count, const HornerRow* rows, int members,
                                 const double* const* d, const double* const* v,
                                 const double* const* a, double* dots) {
  constexpr int kTile = 4;
  alignas(64) double g[kChunk];
  for (int r0 = 0; r0 < count; r0 += kSlots / members) {
    const int rows_here = count - r0 < kSlots / members ? count - r0 : kSlots / members;
    __m512d acc[kSlots][8];
    for (int i = 0; i < rows_here * members; ++i)
      for (auto& x : acc[i]) x = _mm512_setzero_pd();
    for (int m0 = 0; m0 < n; m0 += kChunk) {
      const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
      for (int r = 0; r < rows_here; ++r) {
        const HornerRow& row = rows[r0 + r];
        if (members == 1) {
          fused_avx512<Slope>(n, m0, m1, row, d[0], v[0], a[0], acc[r]);
          continue;
        }
        horner_avx512(row, g, m0, m1, Slope);
        for (int j = 0; j < members; j += kTile) {
          const int tile = members - j < kTile ? members - j : kTile;
          __m512d* A[4] = {acc[r * members + j], nullptr, nullptr, nullptr};
          for (int t = 1; t < tile; ++t) A[t] = acc[r * members + j + t];
          switch (tile) {
            case 4:
              tile_avx512<4, Slope>(n, m0, m1, row.u, g, d + j, v + j, a + j, A);
              break;
            case 3:
              tile_avx512<3, Slope>(n, m0, m1, row.u, g, d + j, v + j, a + j, A);
              break;
            case 2:
              tile_avx512<2, Slope>(n, m0, m1, row.u, g, d + j, v + j, a + j, A);
              break;
            default:
              tile_avx512<1, Slope>(n, m0, m1, row.u, g, d + j, v + j, a + j, A);
              break;
          }
        }
      }
    }
    for (int i = 0; i < rows_here * members; ++i) {
      double* out = dots + 4 * (r0 * members + i);
      for (int q = 0; q < 4; ++q) out[q] = hsum512(_mm512_add_pd(acc[i][q], acc[i][4 + q]));
      if (!Slope) out[3] = 0.0;
    }
  }
}

#endif

// dots[4 (r members + k) + q] for every row and member (members <= kSlots).
void sweep(int n, int count, const HornerRow* rows, int members, const double* const* d,
           const double* const* v, const double* const* a, double* dots, bool slope) {
#ifdef VBI_X86_DISPATCH
  const core::SimdLevel level = core::simd_level();
  if (level >= core::SimdLevel::avx512)
    return slope ? sweep_avx512<true>(n, count, rows, members, d, v, a, dots)
                 : sweep_avx512<false>(n, count, rows, members, d, v, a, dots);
  if (level >= core::SimdLevel::avx2)
    return slope ? sweep_avx2<true>(n, count, rows, members, d, v, a, dots)
                 : sweep_avx2<false>(n, count, rows, members, d, v, a, dots);
#endif
  sweep_default(n, count, rows, members, d, v, a, dots, slope);
}

}  // namespace

void horner_dots_shared(int n, int count, const HornerRow* rows, int members,
                        const double* const* d, const double* const* v, const double* const* a,
                        double* dots, bool slope) {
  if (members <= 0 || count <= 0) return;
  if (members <= kSlots) return sweep(n, count, rows, members, d, v, a, dots, slope);
  // More members than the sums kept at once: in groups of kSlots, U evaluated again per
  // group (to the same bits), each group's dots gathered into place.
  double part[4 * kSlots];
  for (int j = 0; j < members; j += kSlots) {
    const int here = members - j < kSlots ? members - j : kSlots;
    for (int r = 0; r < count; ++r) {
      sweep(n, 1, rows + r, here, d + j, v + j, a + j, part, slope);
      for (int k = 0; k < here; ++k)
        for (int q = 0; q < 4; ++q) dots[4 * (r * members + j + k) + q] = part[4 * k + q];
    }
  }
}

void horner_dots_many(int n, int count, const HornerRow* rows, const double* d, const double* v,
                      const double* a, bool slope) {
  double part[4 * kSlots];
  for (int r0 = 0; r0 < count; r0 += kSlots) {
    const int here = count - r0 < kSlots ? count - r0 : kSlots;
    sweep(n, here, rows + r0, 1, &d, &v, &a, part, slope);
    for (int r = 0; r < here; ++r)
      for (int q = 0; q < 4; ++q) rows[r0 + r].dots[q] = part[4 * r + q];
  }
}

void horner_dots(int n, const double* c0, const double* c1, const double* c2, const double* c3,
                 double s, const double* d, const double* v, const double* a, double* u,
                 double* dots, bool slope) {
  const HornerRow row{{c0, c1, c2, c3}, s, u, dots};
  horner_dots_many(n, 1, &row, d, v, a, slope);
}

}  // namespace vbi::coupling::kernels
