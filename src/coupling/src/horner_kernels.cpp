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
//
// On AVX-512 a lockstep group forms U in registers too, for up to five members at a time,
// whose vectors it reads interleaved in one block (sweep_group_avx512; why at kTileMembers):
// laid out by the caller in the pass that forms a0 (VbiGroup, kernels::load_free_blocks), or
// else copied here chunk by chunk. bench_roofline shows what bounds it: about 0.3 of the
// machine's multiply-add peak, the rest going to the loads of the members' vectors and
// coefficients.
#include <cstddef>

#include "avx512_common.h"
#include "modal_kernels.h"
#include "vbi/core/simd.h"

namespace vbi::coupling::kernels {

namespace {

// Modes per chunk: one chunk of every member's d, v and a (3 KB per member) and of the rows'
// coefficients is swept for all rows before the next, so the members' vectors are read from
// L1 rather than from further out once per row.
constexpr int kChunk = 128;
// (row, member) pairs whose running sums are kept (on the stack) through a whole sweep: the
// twelve channels of the study's truck for a group of five in one sweep, so every chunk of the
// members' vectors comes into L1 once per step, not once per six rows. A standalone loop at
// the study's sizes (1,387 modes, 12 rows, 5 members), side by side: 5.26 us per member and
// step with 32 slots and chunks of 256, 4.45 with 64 slots, 4.25 with 64 and chunks of 128.
constexpr int kSlots = 64;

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

// Eight values at p: all of them (Full, a whole block: a plain load the FMAs can take as
// their memory operand), or the lanes of k with zeros elsewhere.
template <bool Full>
[[VBI_AVX512, gnu::always_inline]] inline __m512d load8(__mmask8 k, const double* p) {
  if constexpr (Full)
    return _mm512_loadu_pd(p);
  else
    return _mm512_maskz_loadu_pd(k, p);
}

// U (into w, and stored) and dU/ds (into y; U again without the slope) of one row on the
// 8-mode block at o by Horner's rule; zeros outside k, as its coefficients are read as zeros
// there. Every path forms U with these operations, so U's bits are the same on all of them.
template <bool Slope, bool Full>
[[VBI_AVX512, gnu::always_inline]] inline void horner_block(const HornerRow& row, __m512d S,
                                                            __m512d S3, int o, __mmask8 k,
                                                            __m512d& w, __m512d& y) {
  const __m512d k3 = load8<Full>(k, row.c[3] + o), k2 = load8<Full>(k, row.c[2] + o),
                k1 = load8<Full>(k, row.c[1] + o);
  w = _mm512_fmadd_pd(k3, S, k2);
  w = _mm512_fmadd_pd(w, S, k1);
  w = _mm512_fmadd_pd(w, S, load8<Full>(k, row.c[0] + o));
  if constexpr (Full)
    _mm512_storeu_pd(row.u + o, w);
  else
    _mm512_mask_storeu_pd(row.u + o, k, w);
  y = w;
  if constexpr (Slope)
    y = _mm512_fmadd_pd(_mm512_fmadd_pd(k3, S3, _mm512_mul_pd(_mm512_set1_pd(2.0), k2)), S, k1);
}

// The four sums of one run (one member) on the 8-mode block at o from U (w) and dU/ds (y).
template <bool Slope, bool Full>
[[VBI_AVX512, gnu::always_inline]] inline void add_block(__m512d (&s)[4], __m512d w, __m512d y,
                                                         const double* d, const double* v,
                                                         const double* a, int o, __mmask8 k) {
  const __m512d dd = load8<Full>(k, d + o);
  s[0] = _mm512_fmadd_pd(w, dd, s[0]);
  s[1] = _mm512_fmadd_pd(w, load8<Full>(k, v + o), s[1]);
  s[2] = _mm512_fmadd_pd(w, load8<Full>(k, a + o), s[2]);
  if constexpr (Slope) s[3] = _mm512_fmadd_pd(y, dd, s[3]);
}

// The four dots of each of `sums` (row, member) pairs from their two halves' lane sums.
template <bool Slope>
[[VBI_AVX512]] void store_dots(const __m512d (*acc)[8], int sums, double* dots) {
  for (int i = 0; i < sums; ++i) {
    double* out = dots + 4 * i;
    for (int q = 0; q < 4; ++q) out[q] = hsum512(_mm512_add_pd(acc[i][q], acc[i][4 + q]));
    if (!Slope) out[3] = 0.0;
  }
}

// One member (a single run) over [m0, m1): U formed in registers and dotted in the same
// pass; the first half of each 16-mode block (and the last chunk's rest of fewer than 16
// modes, masked) into acc[q], the second half into acc[4 + q]. The group path adds the same
// products in the same order into the same lanes, so a run's bits do not depend on whether
// it ran alone or in a lockstep group.
template <bool Slope>
[[VBI_AVX512, gnu::always_inline]] inline void fused_avx512(int n, int m0, int m1,
                                                            const HornerRow& row, const double* d,
                                                            const double* v, const double* a,
                                                            __m512d* acc) {
  const __m512d S = _mm512_set1_pd(row.s), S3 = _mm512_set1_pd(3.0 * row.s);
  __m512d sum[2][4];
  for (int h = 0; h < 2; ++h)
    for (int q = 0; q < 4; ++q) sum[h][q] = acc[4 * h + q];
  constexpr auto kAll = static_cast<__mmask8>(0xFF);
  __m512d w, y;
  int m = m0;
  for (; m + 16 <= m1; m += 16)
    for (int h = 0; h < 2; ++h) {
      horner_block<Slope, true>(row, S, S3, m + 8 * h, kAll, w, y);
      add_block<Slope, true>(sum[h], w, y, d, v, a, m + 8 * h, kAll);
    }
  for (; m < m1; m += 8) {
    const __mmask8 k = lanes_below(m, n);
    horner_block<Slope, false>(row, S, S3, m, k, w, y);
    add_block<Slope, false>(sum[0], w, y, d, v, a, m, k);
  }
  for (int h = 0; h < 2; ++h)
    for (int q = 0; q < 4; ++q) acc[4 * h + q] = sum[h][q];
}

template <bool Slope>
[[VBI_AVX512]] void sweep_one_avx512(int n, int count, const HornerRow* rows, const double* d,
                                     const double* v, const double* a, double* dots) {
  for (int r0 = 0; r0 < count; r0 += kSlots) {
    const int rows_here = count - r0 < kSlots ? count - r0 : kSlots;
    __m512d acc[kSlots][8];
    for (int i = 0; i < rows_here; ++i)
      for (auto& x : acc[i]) x = _mm512_setzero_pd();
    for (int m0 = 0; m0 < n; m0 += kChunk) {
      const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
      for (int r = 0; r < rows_here; ++r)
        fused_avx512<Slope>(n, m0, m1, rows[r0 + r], d, v, a, acc[r]);
    }
    store_dots<Slope>(acc, rows_here, dots + 4 * r0);
  }
}

// A lockstep group's members, at most kTileMembers at a time, are read through one base
// address in the interleaved layout of kernels::MemberBlocks (per 8-mode block, each member's
// d, v and a side by side): every row's pass then reads them as one stream, from L1 after the
// chunk's first row. With a pointer per member vector (fifteen for five members) the compiler
// ran out of registers and reloaded them on every use, and the members were split into tiles
// of four and one, each forming U again. A standalone loop at the study's sizes, old and new
// side by side: 6.4-6.8 us per member and step before, 5.3-5.5 with the members copied chunk by
// chunk into one block (bench_roofline BM_RowSweep/5: 7.3 before, 5.4 then, in two sittings).
// When the caller has laid the members out that way already (VbiGroup does it in the pass
// that forms a0), the copy is skipped.
constexpr int kTileMembers = 5;
static_assert(kTileMembers == kMaxBlockMembers);

// T members' four sums on the 8-mode block whose interleaved values start at x, from U (w)
// and dU/ds (y).
template <int T, bool Slope>
[[VBI_AVX512, gnu::always_inline]] inline void add_members(__m512d (&s)[T][4], __m512d w, __m512d y,
                                                           const double* x) {
  for (int t = 0; t < T; ++t) {
    const __m512d dd = _mm512_load_pd(x + (3 * t) * 8);
    s[t][0] = _mm512_fmadd_pd(w, dd, s[t][0]);
    s[t][1] = _mm512_fmadd_pd(w, _mm512_load_pd(x + (3 * t + 1) * 8), s[t][1]);
    s[t][2] = _mm512_fmadd_pd(w, _mm512_load_pd(x + (3 * t + 2) * 8), s[t][2]);
    if constexpr (Slope) s[t][3] = _mm512_fmadd_pd(y, dd, s[t][3]);
  }
}

// T members on one row over [m0, m1) (their interleaved blocks from X, the block of mode m0):
// the 8-mode blocks that add into half h of the lane sums (fused_avx512's halves), in mode
// order, so each member's sums are its single run's bit for bit. Twenty sums, U, dU/ds and the
// coefficients fit the 32 vector registers; U is formed once per block for all T.
template <int T, bool Slope>
[[VBI_AVX512, gnu::always_inline]] inline void group_half(int n, int m0, int m1, int h,
                                                          const HornerRow& row, const double* X,
                                                          __m512d* const* acc) {
  constexpr int kBlock = 24 * T;  // doubles per 8-mode block of the interleaved layout
  const __m512d S = _mm512_set1_pd(row.s), S3 = _mm512_set1_pd(3.0 * row.s);
  __m512d sum[T][4];
  for (int t = 0; t < T; ++t)
    for (int q = 0; q < 4; ++q) sum[t][q] = acc[t][4 * h + q];
  constexpr auto kAll = static_cast<__mmask8>(0xFF);
  __m512d w, y;
  int m = m0;
  for (; m + 16 <= m1; m += 16) {
    const int o = m + 8 * h;
    horner_block<Slope, true>(row, S, S3, o, kAll, w, y);
    add_members<T, Slope>(sum, w, y, X + ((o - m0) / 8) * kBlock);
  }
  // The rest (only in the last chunk: fewer than 16 modes) belongs to half 0.
  if (h == 0)
    for (; m < m1; m += 8) {
      const __mmask8 k = lanes_below(m, n);
      if (k == kAll)
        horner_block<Slope, true>(row, S, S3, m, k, w, y);
      else
        horner_block<Slope, false>(row, S, S3, m, k, w, y);
      add_members<T, Slope>(sum, w, y, X + ((m - m0) / 8) * kBlock);
    }
  for (int t = 0; t < T; ++t)
    for (int q = 0; q < 4; ++q) acc[t][4 * h + q] = sum[t][q];
}

// Every row for members j .. j + T - 1 over one chunk (their interleaved blocks from X).
template <int T, bool Slope>
[[VBI_AVX512]] void group_rows(int n, int m0, int m1, int rows_here, const HornerRow* rows,
                               int members, int j, const double* X, __m512d (*acc)[8]) {
  for (int r = 0; r < rows_here; ++r) {
    __m512d* A[T];
    for (int t = 0; t < T; ++t) A[t] = acc[r * members + j + t];
    group_half<T, Slope>(n, m0, m1, 0, rows[r], X, A);
    group_half<T, Slope>(n, m0, m1, 1, rows[r], X, A);
  }
}

// group_rows for tiles of 1 to kTileMembers members.
template <bool Slope>
constexpr void (*kGroupRows[kTileMembers])(int, int, int, int, const HornerRow*, int, int,
                                           const double*, __m512d (*)[8]) = {
    group_rows<1, Slope>, group_rows<2, Slope>, group_rows<3, Slope>, group_rows<4, Slope>,
    group_rows<5, Slope>};

// A lockstep group (members > 1): per chunk of modes and tile of members, every row swept
// over the members' interleaved blocks: `blocks` (the caller's layout of every member, when
// members <= kTileMembers), or else a copy of the tile's chunk made here.
template <bool Slope>
[[VBI_AVX512]] void sweep_group_avx512(int n, int count, const HornerRow* rows, int members,
                                       const double* const* d, const double* const* v,
                                       const double* const* a, const double* blocks, double* dots) {
  alignas(64) double X[3 * kTileMembers * kChunk];
  const int tiles = (members + kTileMembers - 1) / kTileMembers;
  for (int r0 = 0; r0 < count; r0 += kSlots / members) {
    const int rows_here = count - r0 < kSlots / members ? count - r0 : kSlots / members;
    __m512d acc[kSlots][8];
    for (int i = 0; i < rows_here * members; ++i)
      for (auto& x : acc[i]) x = _mm512_setzero_pd();
    for (int m0 = 0; m0 < n; m0 += kChunk) {
      const int m1 = n - m0 < kChunk ? n : m0 + kChunk;
      if (blocks) {
        kGroupRows<Slope>[members - 1](n, m0, m1, rows_here, rows + r0, members, 0,
                                       blocks + (m0 / 8) * 24 * members, acc);
        continue;
      }
      const int len = m1 - m0, padded = (len + 7) & ~7;
      // Tiles as even as possible (six members: three and three).
      for (int j = 0, i = 0; i < tiles; ++i) {
        const int tile = (members - j) / (tiles - i);
        for (int t = 0; t < tile; ++t) {
          const double* src[3] = {d[j + t] + m0, v[j + t] + m0, a[j + t] + m0};
          for (int q = 0; q < 3; ++q)
            for (int e = 0; e < padded; e += 8)
              _mm512_store_pd(X + (e / 8) * 24 * tile + (3 * t + q) * 8,
                              _mm512_maskz_loadu_pd(lanes_below(e, len), src[q] + e));
        }
        kGroupRows<Slope>[tile - 1](n, m0, m1, rows_here, rows + r0, members, j, X, acc);
        j += tile;
      }
    }
    store_dots<Slope>(acc, rows_here * members, dots + 4 * r0 * members);
  }
}

#endif

// dots[4 (r members + k) + q] for every row and member (members <= kSlots).
void sweep(int n, int count, const HornerRow* rows, int members, const double* const* d,
           const double* const* v, const double* const* a, const double* blocks, double* dots,
           bool slope) {
#ifdef VBI_X86_DISPATCH
  const core::SimdLevel level = core::simd_level();
  if (level >= core::SimdLevel::avx512 && members == 1)
    return slope ? sweep_one_avx512<true>(n, count, rows, d[0], v[0], a[0], dots)
                 : sweep_one_avx512<false>(n, count, rows, d[0], v[0], a[0], dots);
  if (level >= core::SimdLevel::avx512)
    return slope ? sweep_group_avx512<true>(n, count, rows, members, d, v, a, blocks, dots)
                 : sweep_group_avx512<false>(n, count, rows, members, d, v, a, blocks, dots);
  if (level >= core::SimdLevel::avx2)
    return slope ? sweep_avx2<true>(n, count, rows, members, d, v, a, dots)
                 : sweep_avx2<false>(n, count, rows, members, d, v, a, dots);
#endif
  sweep_default(n, count, rows, members, d, v, a, dots, slope);
}

}  // namespace

void horner_dots_shared(int n, int count, const HornerRow* rows, int members,
                        const double* const* d, const double* const* v, const double* const* a,
                        double* dots, bool slope, const double* blocks) {
  if (members <= 0 || count <= 0) return;
  if (!member_blocks_apply(members)) blocks = nullptr;
  if (members <= kSlots) return sweep(n, count, rows, members, d, v, a, blocks, dots, slope);
  // More members than the sums kept at once: in groups of kSlots, U evaluated again per
  // group (to the same bits), each group's dots gathered into place.
  double part[4 * kSlots];
  for (int j = 0; j < members; j += kSlots) {
    const int here = members - j < kSlots ? members - j : kSlots;
    for (int r = 0; r < count; ++r) {
      sweep(n, 1, rows + r, here, d + j, v + j, a + j, nullptr, part, slope);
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
    sweep(n, here, rows + r0, 1, &d, &v, &a, nullptr, part, slope);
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
