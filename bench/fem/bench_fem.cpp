// Space-frame benchmarks: a generated 3D grid of steel tubes (beams along X, Y and Z,
// base fixed) at about 1,000, 10,000 and 50,000 DOFs. Run, e.g.:
//   bench_fem --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "basis_kernels.h"
#include "vbi/bridges/cfst_arch.h"
#include "vbi/fem/assembly.h"
#include "vbi/fem/modal.h"
#include "vbi/fem/mode_cache.h"
#include "vbi/linsolve/cholmod_factor.h"
#include "vbi/linsolve/eigen.h"
#include "vbi/linsolve/ldlt_factor.h"

namespace {

using namespace vbi::fem;

// Grid dimensions (nodes per axis) giving 6 nx ny nz ~ 1e3, 1e4, 5e4 DOFs.
constexpr std::array<std::array<int, 3>, 3> kGrids = {{{7, 6, 4}, {14, 12, 10}, {26, 20, 16}}};

Model frame(int nx, int ny, int nz) {
  Model m;
  const Material steel = material_preset("Q345");
  m.sections.push_back(hollow_circle_section("tube", steel, 0.4, 0.012));
  auto id = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) m.nodes.push_back({Eigen::Vector3d(4.0 * i, 3.0 * j, 3.5 * k)});
  auto beam = [&](int a, int b, const Eigen::Vector3d& o) {
    Beam e;
    e.node_i = a;
    e.node_j = b;
    e.section = 0;
    e.orientation = o;
    m.beams.push_back(e);
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i + 1 < nx) beam(id(i, j, k), id(i + 1, j, k), Eigen::Vector3d::UnitZ());
        if (j + 1 < ny) beam(id(i, j, k), id(i, j + 1, k), Eigen::Vector3d::UnitZ());
        if (k + 1 < nz) beam(id(i, j, k), id(i, j, k + 1), Eigen::Vector3d::UnitX());
        if (k == 0) m.supports.push_back({id(i, j, k), kAllDofs});
      }
  return m;
}

const Model& cached_frame(int size) {
  static std::array<Model, 3> models;
  Model& m = models[static_cast<size_t>(size)];
  if (m.nodes.empty()) {
    const auto& g = kGrids[static_cast<size_t>(size)];
    m = frame(g[0], g[1], g[2]);
  }
  return m;
}

void BM_Assemble(benchmark::State& state) {
  const Model& m = cached_frame(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(assemble(m));
  state.counters["dofs"] = m.dof_count();
}

void BM_Factorize(benchmark::State& state) {
  const Model& m = cached_frame(static_cast<int>(state.range(0)));
  const AssembledModel sys = assemble(m);
  for (auto _ : state) {
    vbi::linsolve::CholmodFactor f;
    f.factor(sys.K);
    benchmark::DoNotOptimize(f.rows());
  }
  state.counters["dofs"] = sys.reduced_size();
}

void BM_Modes50(benchmark::State& state) {
  const Model& m = cached_frame(static_cast<int>(state.range(0)));
  const AssembledModel sys = assemble(m);
  ModalRequest req;
  req.count = 50;
  for (auto _ : state) benchmark::DoNotOptimize(modal_analysis(m, sys, req));
  state.counters["dofs"] = sys.reduced_size();
}

// All modes below f_max of the default CFST arch bridge (20,292 DOFs): 12 Hz gives 234
// modes, 30 Hz 891. Arg 1 = 0 runs the former single-shift path (one Lanczos run with
// the request doubled from 12 until a mode lies above f_max), 1 the sliced solver.
const AssembledModel& arch_system() {
  static const AssembledModel sys =
      assemble(vbi::bridges::generate_cfst_arch(vbi::bridges::CfstArchParameters{}).model);
  return sys;
}

vbi::linsolve::EigenPairs single_shift_below(const AssembledModel& sys, double lambda_max) {
  const int cap = sys.reduced_size();
  int nev = 12;
  for (;;) {
    vbi::linsolve::EigenPairs ep = vbi::linsolve::single_shift_eigenpairs(sys.K, sys.M, nev, -1.0);
    if (ep.values.maxCoeff() > lambda_max || nev >= cap) return ep;
    nev = std::min(cap, 2 * nev);
  }
}

void BM_ArchModesBelow(benchmark::State& state) {
  const AssembledModel& sys = arch_system();
  const double f_max = static_cast<double>(state.range(0));
  const double lambda_max = std::pow(2.0 * std::numbers::pi * f_max, 2);
  Eigen::Index modes = 0;
  vbi::linsolve::SliceStats stats;
  vbi::linsolve::SliceOptions options;
  options.stats = &stats;
  options.spectra_windows = state.range(1) == 2;  // the windows' previous solver
  for (auto _ : state) {
    vbi::linsolve::EigenPairs ep =
        state.range(1) == 0 ? single_shift_below(sys, lambda_max)
                            : vbi::linsolve::sliced_eigenpairs(sys.K, sys.M, -1.0, lambda_max,
                                                               sys.reduced_size(), options);
    modes = (ep.values.array() < lambda_max).count();
    benchmark::DoNotOptimize(ep);
  }
  state.counters["modes"] = static_cast<double>(modes);
  state.counters["dofs"] = sys.reduced_size();
  if (state.range(1) >= 1) {
    // Work per converged mode: what the slicing strategy costs beyond the modes themselves.
    state.counters["factors"] = stats.factorizations;
    state.counters["lanczos"] = stats.lanczos_runs;
    state.counters["solves"] = static_cast<double>(stats.operator_solves);
    state.counters["careful"] = stats.careful_windows;
    state.counters["probes"] = stats.shift_probes;
  }
}

// Spectrum slicing of the arch below f_max (arg 0) with the window solver's block of arg 1
// vectors (1: the single-vector thick restart of sliced-lanczos-3): the solves count
// right-hand sides, so solves / lanczos is the work per window in vectors.
void BM_ArchLanczosBlock(benchmark::State& state) {
  const AssembledModel& sys = arch_system();
  const double lambda_max =
      std::pow(2.0 * std::numbers::pi * static_cast<double>(state.range(0)), 2);
  vbi::linsolve::SliceStats stats;
  vbi::linsolve::SliceOptions options;
  options.stats = &stats;
  options.lanczos_block = static_cast<int>(state.range(1));
  Eigen::Index modes = 0;
  for (auto _ : state) {
    vbi::linsolve::EigenPairs ep = vbi::linsolve::sliced_eigenpairs(sys.K, sys.M, -1.0, lambda_max,
                                                                    sys.reduced_size(), options);
    modes = ep.values.size();
    benchmark::DoNotOptimize(ep);
  }
  state.counters["modes"] = static_cast<double>(modes);
  state.counters["factors"] = stats.factorizations;
  state.counters["lanczos"] = stats.lanczos_runs;
  state.counters["block_runs"] = stats.block_runs;
  state.counters["solves"] = static_cast<double>(stats.operator_solves);
  state.counters["careful"] = stats.careful_windows;
}

// The thick-restart window solver against Spectra's (the solver before sliced-lanczos-3)
// on the arch below f_max: counters max_rel_dlambda (largest relative eigenvalue
// difference) and min_mac (smallest modal assurance criterion |phi_a^T M phi_b| of
// M-normalised pairs, over modes whose neighbours are 1e-6 relatively apart or more: inside
// tighter clusters any rotation of the cluster's basis is an equally right answer).
void BM_ArchWindowSolversAgree(benchmark::State& state) {
  const AssembledModel& sys = arch_system();
  const double lambda_max =
      std::pow(2.0 * std::numbers::pi * static_cast<double>(state.range(0)), 2);
  double max_rel = 0.0, min_mac = 1.0;
  for (auto _ : state) {
    vbi::linsolve::SliceOptions o;
    const vbi::linsolve::EigenPairs a =
        vbi::linsolve::sliced_eigenpairs(sys.K, sys.M, -1.0, lambda_max, sys.reduced_size(), o);
    o.spectra_windows = true;
    const vbi::linsolve::EigenPairs b =
        vbi::linsolve::sliced_eigenpairs(sys.K, sys.M, -1.0, lambda_max, sys.reduced_size(), o);
    if (a.values.size() != b.values.size()) {
      state.SkipWithError("different mode counts");
      return;
    }
    const Eigen::Index n = a.values.size();
    for (Eigen::Index j = 0; j < n; ++j) {
      max_rel = std::max(max_rel, std::abs(a.values[j] - b.values[j]) / std::abs(b.values[j]));
      const double lo = j > 0 ? b.values[j - 1] : -1e300;
      const double hi = j + 1 < n ? b.values[j + 1] : 1e300;
      const double gap = std::min(b.values[j] - lo, hi - b.values[j]) / std::abs(b.values[j]);
      if (gap < 1e-6) continue;
      const double mac = std::abs(a.vectors.col(j).dot(sys.M * b.vectors.col(j)));
      min_mac = std::min(min_mac, mac);
    }
  }
  state.counters["max_rel_dlambda"] = max_rel;
  state.counters["one_minus_min_mac"] = 1.0 - min_mac;
}

// The two costs a slicing window trades against each other on the arch: one L D L^T
// factorization of K - sigma M at a 30 Hz shift (arg 0), one solve with it (arg 1), one
// mass product (arg 2); args 3.. a solve of arg - 1 right-hand sides at once (the block
// Lanczos's solve).
void BM_ArchShiftedLdlt(benchmark::State& state) {
  const AssembledModel& sys = arch_system();
  const double sigma = std::pow(2.0 * std::numbers::pi * 30.0, 2);
  Eigen::SparseMatrix<double> A = sys.K - sigma * sys.M;
  A.makeCompressed();
  vbi::linsolve::CholmodLdlt f;
  f.factor(A);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 1.0);
  Eigen::VectorXd x(A.rows());
  const int cols = state.range(0) >= 3 ? static_cast<int>(state.range(0)) - 1 : 1;
  const Eigen::MatrixXd B = b.replicate(1, cols);
  Eigen::MatrixXd X(A.rows(), cols);
  for (auto _ : state) {
    if (state.range(0) >= 3) {
      f.solve(B.data(), cols, X.data());
    } else if (state.range(0) == 0) {
      f.factor(A);
    } else if (state.range(0) == 1) {
      f.solve(b.data(), x.data());
    } else {
      x.noalias() = sys.M.transpose() * b;
    }
    benchmark::DoNotOptimize(x.data());
  }
}

// One mass product y = M x with the arch's consistent mass (n = 20,292): arg 0 Eigen's
// row-wise M^T x, arg 1 the Lanczos step's kernel (kernels::symmetric_product, the same
// bits), arg 2 the restart's kernel for 36 columns at once (time per column).
void BM_ArchMassProduct(benchmark::State& state) {
  const AssembledModel& sys = arch_system();
  const Eigen::SparseMatrix<double>& M = sys.M;
  constexpr int kColumns = 36;
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(M.rows(), kColumns);
  Eigen::MatrixXd Y(M.rows(), kColumns);
  for (auto _ : state) {
    if (state.range(0) == 0)
      Y.col(0).noalias() = M.transpose() * X.col(0);
    else if (state.range(0) == 1)
      vbi::linsolve::kernels::symmetric_product(M.rows(), M.outerIndexPtr(), M.innerIndexPtr(),
                                                M.valuePtr(), X.data(), Y.data());
    else
      vbi::linsolve::kernels::symmetric_products(M.rows(), kColumns, M.outerIndexPtr(),
                                                 M.innerIndexPtr(), M.valuePtr(), X.data(),
                                                 X.rows(), Y.data(), Y.rows());
    benchmark::DoNotOptimize(Y.data());
  }
  if (state.range(0) == 2) state.SetItemsProcessed(state.iterations() * kColumns);
}

// Spectrum slicing of the arch below f_max with window_modes = arg 1: small windows need
// more factorizations, large ones a longer Lanczos basis to orthogonalise against.
void BM_ArchSliceWindow(benchmark::State& state) {
  const AssembledModel& sys = arch_system();
  const double lambda_max =
      std::pow(2.0 * std::numbers::pi * static_cast<double>(state.range(0)), 2);
  vbi::linsolve::SliceOptions options;
  options.window_modes = static_cast<int>(state.range(1));
  Eigen::Index modes = 0;
  for (auto _ : state) {
    vbi::linsolve::EigenPairs ep = vbi::linsolve::sliced_eigenpairs(sys.K, sys.M, -1.0, lambda_max,
                                                                    sys.reduced_size(), options);
    modes = ep.values.size();
    benchmark::DoNotOptimize(ep);
  }
  state.counters["modes"] = static_cast<double>(modes);
}

// All modes below f_max of the arch through fem::modal_analysis: arg 1 = 0 solves, 1
// reads the eigenpairs from a mode cache filled beforehand (the warm start of a study).
void BM_ArchModalAnalysis(benchmark::State& state) {
  static const vbi::bridges::GeneratedBridge bridge =
      vbi::bridges::generate_cfst_arch(vbi::bridges::CfstArchParameters{});
  const AssembledModel& sys = arch_system();
  ModalRequest req;
  req.count = 2000;
  req.max_frequency_hz = static_cast<double>(state.range(0));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("vbi-bench-mode-cache-{}", ::getpid());
  const ModeCache cache(dir);
  const bool warm = state.range(1) == 1;
  if (warm) modal_analysis(bridge.model, sys, req, &cache);
  Eigen::Index modes = 0;
  for (auto _ : state) {
    const ModalResult r = modal_analysis(bridge.model, sys, req, warm ? &cache : nullptr);
    modes = r.omega.size();
    benchmark::DoNotOptimize(r);
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  state.counters["modes"] = static_cast<double>(modes);
}

// One Gram-Schmidt pass of the thick-restart Lanczos step on the arch's sizes (n = 20,292
// DOFs, 32 of a 49-vector basis): c = Z^T w, w -= V c, by Eigen's products (arg 0, the
// solver before) or by linsolve's kernels (arg 1). Between passes 16 MB are streamed
// (untimed), as a sparse solve between two steps does, so V and Z come from memory, not
// from a cache they would never sit in during a real run.
void BM_GramSchmidtPass(benchmark::State& state) {
  constexpr Eigen::Index n = 20292, m = 49, k = 32;
  const Eigen::MatrixXd V = Eigen::MatrixXd::Random(n, m), Z = Eigen::MatrixXd::Random(n, m);
  Eigen::VectorXd w = Eigen::VectorXd::Random(n), c(k);
  std::vector<double> other(2'000'000, 1.0);
  double sink = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    for (std::size_t i = 0; i < other.size(); i += 8) sink += other[i];
    w = Eigen::VectorXd::Random(n);
    state.ResumeTiming();
    if (state.range(0) == 0) {
      c.noalias() = Z.leftCols(k).transpose() * w;
      w.noalias() -= V.leftCols(k) * c;
    } else {
      vbi::linsolve::kernels::transpose_product(n, k, Z.data(), n, w.data(), c.data());
      vbi::linsolve::kernels::subtract_product(n, k, V.data(), n, c.data(), w.data());
    }
    benchmark::DoNotOptimize(w.data());
  }
  benchmark::DoNotOptimize(sink);
}

// Fixed iteration counts keep the whole run to about two minutes on two cores.
BENCHMARK(BM_Assemble)->Unit(benchmark::kMillisecond)->Arg(0)->Iterations(50);
BENCHMARK(BM_Assemble)->Unit(benchmark::kMillisecond)->Arg(1)->Iterations(10);
BENCHMARK(BM_Assemble)->Unit(benchmark::kMillisecond)->Arg(2)->Iterations(2);
BENCHMARK(BM_Factorize)->Unit(benchmark::kMillisecond)->Arg(0)->Iterations(50);
BENCHMARK(BM_Factorize)->Unit(benchmark::kMillisecond)->Arg(1)->Iterations(5);
BENCHMARK(BM_Factorize)->Unit(benchmark::kMillisecond)->Arg(2)->Iterations(1);
BENCHMARK(BM_Modes50)->Unit(benchmark::kMillisecond)->Arg(0)->Iterations(5);
BENCHMARK(BM_Modes50)->Unit(benchmark::kMillisecond)->Arg(1)->Iterations(1);
BENCHMARK(BM_Modes50)->Unit(benchmark::kMillisecond)->Arg(2)->Iterations(1);
// Before/after side by side; the 30 Hz single-shift case alone takes about 5 minutes.
BENCHMARK(BM_ArchModesBelow)
    ->Unit(benchmark::kSecond)
    ->ArgNames({"f_max_hz", "sliced"})
    ->Args({12, 0})
    ->Args({12, 1})
    ->Args({30, 1})
    ->Args({30, 0})
    ->Args({45, 1})
    ->Args({45, 2})
    ->Iterations(1);
BENCHMARK(BM_ArchLanczosBlock)
    ->Unit(benchmark::kSecond)
    ->ArgNames({"f_max_hz", "block"})
    ->ArgsProduct({{45}, {1, 2, 3, 4}})
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(BM_ArchWindowSolversAgree)->Unit(benchmark::kSecond)->Arg(45)->Iterations(1);
BENCHMARK(BM_GramSchmidtPass)
    ->Unit(benchmark::kMicrosecond)
    ->ArgName("kernels")
    ->DenseRange(0, 1)
    ->Iterations(500);
BENCHMARK(BM_ArchShiftedLdlt)->Unit(benchmark::kMillisecond)->Arg(0)->Iterations(10);
BENCHMARK(BM_ArchShiftedLdlt)->Unit(benchmark::kMillisecond)->Arg(1)->Iterations(200);
BENCHMARK(BM_ArchShiftedLdlt)->Unit(benchmark::kMillisecond)->Arg(2)->Iterations(500);
BENCHMARK(BM_ArchShiftedLdlt)->Unit(benchmark::kMillisecond)->DenseRange(3, 9)->Iterations(100);
BENCHMARK(BM_ArchMassProduct)
    ->Unit(benchmark::kMicrosecond)
    ->ArgName("kernel")
    ->DenseRange(0, 2)
    ->Iterations(300);
BENCHMARK(BM_ArchSliceWindow)
    ->Unit(benchmark::kSecond)
    ->ArgNames({"f_max_hz", "window"})
    ->ArgsProduct({{20}, {16, 24, 32}})
    ->Args({45, 24})
    ->Iterations(1);
BENCHMARK(BM_ArchModalAnalysis)
    ->Unit(benchmark::kSecond)
    ->ArgNames({"f_max_hz", "cached"})
    ->Args({12, 0})
    ->Args({12, 1})
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
