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

// Why the product runs in chunks of modes: a 4 x 4 tile reads four station rows and four
// state columns, 44 KB at the study's 1,387 modes, more than L1 (32 KB on AMD Zen 4), so
// every tile brought its rows in from L2 again. In chunks of at most kChunkModes modes a row
// tile's four rows (12 KB) stay in L1 while the block's column tiles stream past them, and the
// tile kernel ran at 30 GFMA/s unchunked against 54 chunked (the block of 201 stations x 64
// steps x 1,387 modes: 0.60 against 0.33 ms, AMD EPYC, AVX-512F). A chunk is a whole number
// of vector widths and the chunks run in order, so every lane sums the same modes in the same
// order as one pass over all of them: the numbers are the same bit for bit. The AVX2 and
// baseline tiles gained nothing from chunks on that machine (AVX2: 0.72 ms either way, 0.74
// chunked), so they take all the modes in one pass.
constexpr int kChunkModes = 768;
// Column tiles whose partial sums are kept between chunks (on the stack): 64 steps, the
// envelope's block.
constexpr int kGroupTiles = 16;

// The chunk length: n split into equal chunks of at most kChunkModes, rounded up to `width`
// (all of n in one pass when width is 0).
int chunk_length(int n, int width) {
  if (width == 0) return std::max(1, n);
  const int chunks = std::max(1, (n + kChunkModes - 1) / kChunkModes);
  const int per = (n + chunks - 1) / chunks;
  return std::max(width, (per + width - 1) / width * width);
}

// The tile kernels, one per instruction set. Each keeps a tile's partial sums in `state`
// (kStateFloats floats, 64-byte aligned) between chunks of kChunkWidth-mode multiples (0: the
// tile takes all modes in one pass): start() clears it, accumulate() adds
// the modes [m0, m1), finish() gives the sixteen sums t[4 p + q] = sum_m a_p[m] b_q[m].

// t[4 p + q] += sum_{from <= m < to} a_p[m] b_q[m], in order of m.
[[gnu::always_inline]] inline void tile_body(const float* const* a, const float* const* b, float* t,
                                             int from, int to) {
  for (int m = from; m < to; ++m)
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q) t[4 * p + q] += a[p][m] * b[q][m];
}

struct DefaultTile {
  static constexpr int kChunkWidth = 0, kStateFloats = 16;
  static void start(float* state) { std::fill(state, state + 16, 0.0f); }
  static void accumulate(const float* const* a, const float* const* b, int m0, int m1, int /*n*/,
                         float* state) {
    tile_body(a, b, state, m0, m1);
  }
  static void finish(const float* const* /*a*/, const float* const* /*b*/, int /*n*/,
                     const float* state, float* t) {
    std::copy(state, state + 16, t);
  }
};

#ifdef VBI_X86_DISPATCH
// Sixteen floats per register, sixteen accumulators, eight loads per sixteen FMAs; the
// remainder of the modes through masked loads (zeros beyond n). Lane l sums the modes
// m = l mod 16 by FMA from zero; the sum adds the lane pairs (l, l + 8) in order of l to a zero
// (station_extremes and the tests rely on this order).
struct Avx512Tile {
  static constexpr int kChunkWidth = 16, kStateFloats = 16 * 16;
  [[gnu::target("avx512f,avx2,fma")]] static void start(float* state) {
    for (int k = 0; k < 16; ++k) _mm512_store_ps(state + 16 * k, _mm512_setzero_ps());
  }
  [[gnu::target("avx512f,avx2,fma")]] static void accumulate(const float* const* a,
                                                             const float* const* b, int m0, int m1,
                                                             int n, float* state) {
    __m512* const held = reinterpret_cast<__m512*>(state);
    __m512 acc[16];
#pragma GCC unroll 16
    for (int k = 0; k < 16; ++k) acc[k] = held[k];
    for (int m = m0; m < m1; m += 16) {
      const __mmask16 k = m + 16 <= n ? static_cast<__mmask16>(0xFFFF)
                                      : static_cast<__mmask16>((1u << (n - m)) - 1u);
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
#pragma GCC unroll 16
    for (int k = 0; k < 16; ++k) held[k] = acc[k];
  }
  static void finish(const float* const* /*a*/, const float* const* /*b*/, int /*n*/,
                     const float* state, float* t) {
    for (int k = 0; k < 16; ++k) {
      const float* v = state + 16 * k;
      float s = 0.0f;
      for (int i = 0; i < 8; ++i) s += v[i] + v[i + 8];
      t[k] = s;
    }
  }
};

// Eight floats per register; two rows of the tile per pass so that the eight accumulators,
// two row and four column registers fit the sixteen. The last n mod 8 modes are added after
// the lanes' sum, in order of m.
struct Avx2Tile {
  static constexpr int kChunkWidth = 0, kStateFloats = 16 * 8;
  static void start(float* state) { std::fill(state, state + kStateFloats, 0.0f); }
  [[gnu::target("avx2,fma")]] static void accumulate(const float* const* a, const float* const* b,
                                                     int m0, int m1, int n, float* state) {
    const int end = std::min(m1, n - n % 8);
    for (int p0 = 0; p0 < 4; p0 += 2) {
      float* s = state + 8 * 8 * (p0 / 2);
      __m256 acc[8];
#pragma GCC unroll 8
      for (int k = 0; k < 8; ++k) acc[k] = _mm256_load_ps(s + 8 * k);
      for (int m = m0; m < end; m += 8) {
        const __m256 x0 = _mm256_loadu_ps(a[p0] + m), x1 = _mm256_loadu_ps(a[p0 + 1] + m);
        for (int q = 0; q < 4; ++q) {
          const __m256 y = _mm256_loadu_ps(b[q] + m);
          acc[q] = _mm256_fmadd_ps(x0, y, acc[q]);
          acc[4 + q] = _mm256_fmadd_ps(x1, y, acc[4 + q]);
        }
      }
#pragma GCC unroll 8
      for (int k = 0; k < 8; ++k) _mm256_store_ps(s + 8 * k, acc[k]);
    }
  }
  [[gnu::target("avx2,fma")]] static void finish(const float* const* a, const float* const* b,
                                                 int n, const float* state, float* t) {
    for (int p0 = 0; p0 < 4; p0 += 2)
      for (int k = 0; k < 8; ++k) {
        const float* v = state + 8 * 8 * (p0 / 2) + 8 * k;
        t[4 * p0 + k] = ((v[0] + v[4]) + (v[1] + v[5])) + ((v[2] + v[6]) + (v[3] + v[7]));
      }
    tile_body(a, b, t, n - n % 8, n);
  }
};
#endif

// out = R^T Q by 4 x 4 tiles: per group of column tiles and row tile, the modes in chunks.
template <class Tile>
void blocked_rows_dot_columns(int n, int rows, const float* R, long ldr, int cols, const float* Q,
                              long ldq, const float* zeros, double* out, long ldo) {
  const int chunk = chunk_length(n, Tile::kChunkWidth);
  alignas(64) float state[kGroupTiles][Tile::kStateFloats];
  for (int g0 = 0; g0 < cols; g0 += 4 * kGroupTiles) {
    const int tiles = std::min(kGroupTiles, (cols - g0 + 3) / 4);
    for (int i0 = 0; i0 < rows; i0 += 4) {
      const float* a[4];
      for (int k = 0; k < 4; ++k) a[k] = i0 + k < rows ? R + (i0 + k) * ldr : zeros;
      // The column pointers of tile t (padded with the zero vector past the last column).
      auto columns = [&](int t, const float** b) {
        for (int k = 0; k < 4; ++k) {
          const int j = g0 + 4 * t + k;
          b[k] = j < cols ? Q + j * ldq : zeros;
        }
      };
      for (int t = 0; t < tiles; ++t) Tile::start(state[t]);
      for (int m0 = 0; m0 < n; m0 += chunk)
        for (int t = 0; t < tiles; ++t) {
          const float* b[4];
          columns(t, b);
          Tile::accumulate(a, b, m0, std::min(n, m0 + chunk), n, state[t]);
        }
      for (int t = 0; t < tiles; ++t) {
        const float* b[4];
        columns(t, b);
        float sums[16];
        Tile::finish(a, b, n, state[t], sums);
        const int j0 = g0 + 4 * t;
        for (int p = 0; p < 4 && i0 + p < rows; ++p)
          for (int q = 0; q < 4 && j0 + q < cols; ++q)
            out[(j0 + q) * ldo + (i0 + p)] = static_cast<double>(sums[4 * p + q]);
      }
    }
  }
}

#ifdef VBI_X86_DISPATCH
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
#ifdef VBI_X86_DISPATCH
  const int l = level();
  if (l == 2)
    return blocked_rows_dot_columns<Avx512Tile>(n, rows, R, ldr, cols, Q, ldq, zeros, out, ldo);
  if (l == 1)
    return blocked_rows_dot_columns<Avx2Tile>(n, rows, R, ldr, cols, Q, ldq, zeros, out, ldo);
#endif
  blocked_rows_dot_columns<DefaultTile>(n, rows, R, ldr, cols, Q, ldq, zeros, out, ldo);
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
