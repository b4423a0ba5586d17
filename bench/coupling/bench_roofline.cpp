// How close the modal coupled step's two hottest loops run to this machine's arithmetic
// peak: the row sweep (TyreChannels' products of the rows U at the tyres with every
// lockstep member's state, src/coupling/src/horner_kernels.cpp) and the channel loads'
// subtraction (src/coupling/src/modal_kernels.cpp), at the default study's sizes, against
// a loop of independent fused multiply-adds at the vector width the kernels use.
//   bench_roofline --benchmark_report_aggregates_only=true
// Counters: gfma_s = 1e9 double-precision multiply-adds per second, counted as the
// kernels' arithmetic needs them (a product and a sum are one, as is a lone product);
// of_peak = gfma_s / the peak loop's gfma_s, measured once at start-up in the same process.
// of_peak near 1 means the loop is bound by the FMA units, and only less arithmetic (fewer
// modes, rows or members, or narrower numbers) makes it faster.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <random>
#include <vector>

#include "modal_kernels.h"
#include "vbi/core/simd.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define VBI_BENCH_X86 1
#endif

namespace {

using namespace vbi;

// The default study's sizes (scenes/shenyang-arch/study.toml): the original bridge's 1,387
// modes below 45 Hz, the 12-DOF truck's six tyres each with a vertical and a lateral channel,
// and lockstep groups of five realisations.
constexpr int kModes = 1387;
constexpr int kRows = 12;

// Independent chains of multiply-adds, enough to cover the FMA latency on every port.
constexpr int kChains = 16;

#ifdef VBI_BENCH_X86
[[gnu::target("avx512f"), gnu::noinline]] double peak_avx512(long iterations) {
  __m512d acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm512_set1_pd(1e-3 * i);
  const __m512d x = _mm512_set1_pd(0.999999), y = _mm512_set1_pd(1e-9);
  for (long k = 0; k < iterations; ++k)
    for (int i = 0; i < kChains; ++i) acc[i] = _mm512_fmadd_pd(acc[i], x, y);
  __m512d s = acc[0];
  for (int i = 1; i < kChains; ++i) s = _mm512_add_pd(s, acc[i]);
  alignas(64) double t[8];
  _mm512_store_pd(t, s);
  return t[0];
}

[[gnu::target("avx2,fma"), gnu::noinline]] double peak_avx2(long iterations) {
  __m256d acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm256_set1_pd(1e-3 * i);
  const __m256d x = _mm256_set1_pd(0.999999), y = _mm256_set1_pd(1e-9);
  for (long k = 0; k < iterations; ++k)
    for (int i = 0; i < kChains; ++i) acc[i] = _mm256_fmadd_pd(acc[i], x, y);
  __m256d s = acc[0];
  for (int i = 1; i < kChains; ++i) s = _mm256_add_pd(s, acc[i]);
  alignas(32) double t[4];
  _mm256_store_pd(t, s);
  return t[0];
}
#endif

// Lanes per vector at the level the kernels dispatch to (VBI_SIMD and the CPU).
int lanes() {
  switch (core::simd_level()) {
    case core::SimdLevel::avx512:
      return 8;
    case core::SimdLevel::avx2:
      return 4;
    default:
      return 1;
  }
}

// Multiply-adds per second of the peak loop: the best of five 0.1 s runs.
double peak_fma_per_s() {
  static const double peak = [] {
    double best = 0.0;
    for (int run = 0; run < 5; ++run) {
      constexpr long kIterations = 2'000'000;
      const auto t0 = std::chrono::steady_clock::now();
      double sink = 0.0;
#ifdef VBI_BENCH_X86
      if (lanes() == 8)
        sink = peak_avx512(kIterations);
      else if (lanes() == 4)
        sink = peak_avx2(kIterations);
#endif
      benchmark::DoNotOptimize(sink);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (sink != 0.0 && s > 0.0)
        best = std::max(best, static_cast<double>(kIterations) * kChains * lanes() / s);
    }
    return best;
  }();
  return peak;
}

struct Data {
  std::vector<std::vector<double>> coeff, u, d, v, a, w;
  std::vector<double> dinv;
  std::vector<coupling::kernels::HornerRow> rows;
  std::vector<const double*> dp, vp, ap, wp, a0p;
  std::vector<double> U;  // kRows columns of kModes
  std::vector<double> dots;
};

Data make_data(int members) {
  Data x;
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  auto fill = [&](std::vector<double>& v) {
    v.resize(kModes);
    for (double& e : v) e = uni(gen);
  };
  x.coeff.resize(4 * kRows);
  for (auto& c : x.coeff) fill(c);
  x.u.resize(kRows);
  for (auto& c : x.u) c.assign(kModes, 0.0);
  for (auto* vs : {&x.d, &x.v, &x.a, &x.w}) {
    vs->resize(static_cast<std::size_t>(members));
    for (auto& e : *vs) fill(e);
  }
  fill(x.dinv);
  for (int r = 0; r < kRows; ++r) {
    const auto c = static_cast<std::size_t>(4 * r);
    x.rows.push_back(
        {{x.coeff[c].data(), x.coeff[c + 1].data(), x.coeff[c + 2].data(), x.coeff[c + 3].data()},
         0.1 + 0.07 * r,
         x.u[static_cast<std::size_t>(r)].data(),
         nullptr});
  }
  x.U.resize(static_cast<std::size_t>(kRows) * kModes);
  for (double& e : x.U) e = uni(gen);
  for (int k = 0; k < members; ++k) {
    const auto i = static_cast<std::size_t>(k);
    x.dp.push_back(x.d[i].data());
    x.vp.push_back(x.v[i].data());
    x.ap.push_back(x.a[i].data());
    x.a0p.push_back(x.a[i].data());
    x.wp.push_back(x.w[i].data());  // the first kRows values are the channel loads
  }
  x.dots.resize(static_cast<std::size_t>(4 * kRows * members));
  return x;
}

// The row sweep with its slope products, as the lockstep group calls it once per step.
void BM_RowSweep(benchmark::State& state) {
  const int members = static_cast<int>(state.range(0));
  Data x = make_data(members);
  const double peak = peak_fma_per_s();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    coupling::kernels::horner_dots_shared(kModes, kRows, x.rows.data(), members, x.dp.data(),
                                          x.vp.data(), x.ap.data(), x.dots.data(), true);
    benchmark::DoNotOptimize(x.dots.data());
    benchmark::ClobberMemory();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Per row and mode: U by Horner (3) and its slope (3), once for the group; then U.d, U.v,
  // U.a and dU/ds.d for each member (4 each).
  const double per_call = static_cast<double>(kRows) * kModes * (6.0 + 4.0 * members);
  const double rate = per_call * static_cast<double>(state.iterations()) / s;
  state.counters["gfma_s"] = rate * 1e-9;
  state.counters["of_peak"] = peak > 0.0 ? rate / peak : 0.0;
  state.counters["peak_gfma_s"] = peak * 1e-9;
  state.counters["us_per_member"] = s / static_cast<double>(state.iterations()) / members * 1e6;
}

// a_b = a_b0 - A^-1 U w for every member: one pass over the rows U per step.
void BM_SubtractLoads(benchmark::State& state) {
  const int members = static_cast<int>(state.range(0));
  Data x = make_data(members);
  const double peak = peak_fma_per_s();
  std::vector<std::vector<double>> out(static_cast<std::size_t>(members),
                                       std::vector<double>(kModes));
  std::vector<double*> op;
  for (auto& o : out) op.push_back(o.data());
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    coupling::kernels::subtract_channel_loads_shared(kModes, kRows, x.U.data(), kModes, members,
                                                     x.wp.data(), x.dinv.data(), x.a0p.data(),
                                                     op.data());
    benchmark::DoNotOptimize(op.data());
    benchmark::ClobberMemory();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Per member and mode: the weighted sum of the kRows rows, then the scaled subtraction.
  const double per_call = static_cast<double>(members) * kModes * (kRows + 1.0);
  const double rate = per_call * static_cast<double>(state.iterations()) / s;
  state.counters["gfma_s"] = rate * 1e-9;
  state.counters["of_peak"] = peak > 0.0 ? rate / peak : 0.0;
  state.counters["us_per_member"] = s / static_cast<double>(state.iterations()) / members * 1e6;
}

BENCHMARK(BM_RowSweep)->Arg(1)->Arg(5)->Repetitions(5);
BENCHMARK(BM_SubtractLoads)->Arg(1)->Arg(5)->Repetitions(5);

}  // namespace

BENCHMARK_MAIN();
