// What recording the deck envelopes costs. Two views:
//  - BM_Realisation/0 and /1: one whole realisation of the coarse arch
//    (tests/simulation/data/arch-coarse.toml: modal, 874 modes to 45 Hz, 11,400 steps)
//    without and with the envelope observer; the difference is the cost.
//  - BM_EnvelopeStep: the observer alone, per step, on a state of that size.
// Run: build/release/bench/simulation/bench_envelope --benchmark_repetitions=3
//      (VBI_BENCH_CACHE=DIR reuses a mode cache; default: none, the modal analysis runs once)
// Measured (AMD EPYC, AVX-512F; medians of 5, three runs alternating with the build before):
//  - BM_EnvelopeStep: 15.1 / 14.2 / 14.4 us with every tile over all 874 modes, 7.59 / 8.38 /
//    8.37 us with the modes in chunks (envelope_kernels.cpp, kChunkModes).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "vbi/simulation/envelope.h"
#include "vbi/simulation/run_case.h"
#include "vbi/simulation/scene_input.h"

namespace {

using namespace vbi::simulation;

struct Fixture {
  StudySpec study;
  std::unique_ptr<PreparedCase> prep;
};

Fixture& fixture() {
  static std::unique_ptr<Fixture> f;
  if (f) return *f;
  f = std::make_unique<Fixture>();
  f->study = load_study(std::string(VBI_SOURCE_DIR) + "/tests/simulation/data/arch-coarse.toml");
  const char* cache = std::getenv("VBI_BENCH_CACHE");
  f->prep = std::make_unique<PreparedCase>(
      f->study.cases.front(), cache ? std::filesystem::path(cache) : std::filesystem::path());
  return *f;
}

void BM_Realisation(benchmark::State& state) {
  Fixture& f = fixture();
  RunOptions o;
  o.record_envelope = state.range(0) != 0;
  for (auto _ : state) {
    auto r = run_realisation(*f.prep, f.prep->base_seed(), o);
    benchmark::DoNotOptimize(r.envelope.w_min_m.data());
  }
  state.counters["steps"] = static_cast<double>(f.prep->steps());
}
BENCHMARK(BM_Realisation)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

void BM_EnvelopeStep(benchmark::State& state) {
  Fixture& f = fixture();
  const int nb = f.prep->bridge().size();
  Eigen::VectorXd d = Eigen::VectorXd::Random(nb), v = Eigen::VectorXd::Random(nb),
                  a = Eigen::VectorXd::Random(nb);
  Envelope e;
  EnvelopeObserver obs(f.prep->deck_line(), nb, 1, e);
  long step = 0;
  for (auto _ : state) {
    obs.on_step({step++, 0.0, d, v, a});
  }
  obs.finish();
  benchmark::DoNotOptimize(e.w_min_m.data());
  state.counters["modes"] = nb;
  state.counters["stations"] = static_cast<double>(f.prep->deck_line().size());
}
BENCHMARK(BM_EnvelopeStep)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
