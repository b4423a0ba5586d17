// Time per coupled step of the vehicle-bridge integration (Newmark average
// acceleration): one 12-DOF truck on the deck of a coarsened CFST arch bridge
// (about 10,000 reduced DOFs), in the modal form with ~1,400 modes (the size of
// the default study's modal basis, 1,387 modes below 45 Hz) and in the full-FE
// form. Both use the same time step, road (grade B, tabulated as PreparedCase
// does) and truck, every tyre on the deck. E.g.
//   bench_coupling --benchmark_report_aggregates_only=true
// VBI_BENCH_MODES=N changes the number of modes, VBI_BENCH_REPS=N the repetitions of each
// benchmark (5; more for a longer perf record), VBI_BENCH_CACHE=DIR reads (and stores) the
// modes in a mode cache so the set-up skips the eigensolver. The factorisations and the road
// tabulation are done before timing: what is timed is the per-step cost of a run.
//
// The file uses only the interface that the coupled solver has had since its start
// (VbiSystem, integrate, ModalBridge, FullBridge), so the same source can be built
// against an older checkout to measure before and after side by side; the lockstep group's
// benchmark (BM_StepsModalLockstep: per realisation-step) only where vbi_group.h exists.
// Measured side by side with main 58c1d34's binary on the shared 2-core VM (2026-12-16, 5
// repetitions, medians of two rounds, cpu_us_per_step): BM_StepsModal 19.6 / 20.3 (main) and
// 19.6 / 20.1 (this); BM_StepsModalLockstep/5 15.3 / 15.7, /10 14.2 / 15.0 per
// realisation-step.
// After the value-form row sweep (src/coupling/src/horner_kernels.cpp), against 0b3fdff's
// binary, three rounds: BM_StepsModal 19.7-19.8 (before) and 20.3-20.7 (after) us per step;
// BM_StepsModalLockstep/5 15.1-15.4 and 12.3-12.6 us per realisation-step.
// Session of 2026-12-17 (five alternating runs each, medians of BM_StepsModalLockstep/5, us
// per realisation-step): the AVX-512 group row sweep 13.11 -> 11.83; Eigen's heap on 64-byte
// lines 12.30 -> 10.87; one active-set elimination per group step 10.51 -> 10.14.
// bench_roofline puts the row sweep at about 0.3 of the machine's multiply-add peak.
// Session of 2026-12-17, later (three alternating runs, medians of BM_StepsModalLockstep/5):
// 9.99 before; the members laid out for the sweep by the a0 pass and U's columns on 64-byte
// lines 9.68; all twelve rows in one sweep (64 slots, chunks of 128 modes) 9.58.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <optional>

#include "vbi/bridges/cfst_arch.h"
#include "vbi/coupling/full_bridge.h"
#include "vbi/coupling/modal_bridge.h"
#include "vbi/coupling/vbi_system.h"
#if __has_include("vbi/coupling/vbi_group.h")
#include "vbi/coupling/vbi_group.h"
#define VBI_BENCH_LOCKSTEP 1
#endif
#include "vbi/fem/assembly.h"
#include "vbi/fem/deck.h"
#include "vbi/fem/modal.h"
#include "vbi/fem/mode_cache.h"
#include "vbi/integration/newmark.h"
#include "vbi/road/profile.h"
#include "vbi/road/sampled.h"
#include "vbi/simulation/vehicle_input.h"

namespace {

using namespace vbi;

constexpr double kDampingRatio = 0.02;  // as scenes/shenyang-arch (analysis.damping_ratio)
constexpr double kSpeed = 60.0 / 3.6;   // m/s, the paper's 60 km/h
constexpr long kModalSteps = 2000;      // 28 m of travel: the truck stays on the main span
constexpr long kFullSteps = 200;
constexpr unsigned kMaxMembers = 10;  // realisations of the lockstep benchmark, at most

int repetitions() {
  const char* env = std::getenv("VBI_BENCH_REPS");
  return env ? std::max(1, std::atoi(env)) : 5;
}

int modes_requested() {
  const char* env = std::getenv("VBI_BENCH_MODES");
  return env ? std::max(10, std::atoi(env)) : 1400;
}

struct Fixture {
  bridges::GeneratedBridge bridge;
  fem::AssembledModel system;
  std::unique_ptr<coupling::ModalBridge> modal;
  std::unique_ptr<coupling::FullBridge> full;
  coupling::VehicleInstance truck;
  std::shared_ptr<const road::Profile> road;
  /// Further realisations of the same grade (seeds 1, 2, ...) for the lockstep benchmark.
  std::vector<std::shared_ptr<const road::Profile>> more_roads;
  double dt = 0;
  int modes = 0;
};

// The Shenyang arch with its default sections on a coarser mesh (deck elements
// 2.5 m instead of 1.5 m, 4 slab strips instead of 7, rib elements 4 m instead
// of 2.5 m): 10,206 reduced DOFs instead of 20,292.
bridges::CfstArchParameters coarse_arch() {
  bridges::CfstArchParameters p;
  p.deck.element_length_m = 2.5;
  p.deck.strip_lines = 4;
  p.mesh.rib_element_m = 4.0;
  return p;
}

void warm_up(Fixture& f, coupling::BridgeRepresentation& bridge) {
  coupling::VbiSystem sys(f.bridge.model, f.bridge.deck, bridge, {f.truck}, f.road);
  Eigen::VectorXd d0 = Eigen::VectorXd::Zero(sys.size()), v0 = d0;
  d0.tail(f.truck.assembled.size()) = sys.equilibrium_state(0.0);
  integration::integrate(sys, integration::NewmarkParameters::average_acceleration(),
                         {0.0, f.dt, 2}, d0, v0, {});
}

Fixture& fixture() {
  static std::unique_ptr<Fixture> cached;
  if (cached) return *cached;
  auto f = std::make_unique<Fixture>();
  f->bridge = bridges::generate_cfst_arch(coarse_arch());
  fem::validate_deck(f->bridge.model, f->bridge.deck);
  f->system = fem::assemble(f->bridge.model);

  fem::ModalRequest req;
  req.count = modes_requested();
  std::optional<fem::ModeCache> cache;
  if (const char* dir = std::getenv("VBI_BENCH_CACHE"); dir && *dir) cache.emplace(dir);
  fem::ModalResult modes =
      fem::modal_analysis(f->bridge.model, f->system, req, cache ? &*cache : nullptr);
  f->modes = static_cast<int>(modes.omega.size());
  const double f_high = modes.frequency_hz[f->modes - 1];
  f->modal = std::make_unique<coupling::ModalBridge>(
      modes, Eigen::VectorXd::Constant(f->modes, kDampingRatio));
  // Full form: Rayleigh damping through the first and highest retained mode (as run_case.cpp).
  const Eigen::Vector2d ab =
      fem::rayleigh_coefficients(modes.frequency_hz[0], kDampingRatio, f_high, kDampingRatio);
  f->full = std::make_unique<coupling::FullBridge>(f->system, ab[0], ab[1], f_high);

  auto& t = f->truck;
  t.name = "truck";
  t.model = simulation::load_vehicle_preset("truck-12dof");
  t.assembled = vehicle::assemble(t.model);
  t.speed = kSpeed;
  t.direction = 1;
  t.lane_y = f->bridge.lanes.front().y;
  // Reference point at the start of the main span: every tyre is on the deck throughout.
  t.start_x = f->bridge.deck.x_start + 130.0;

  // Grade B geometric mean, 1000 harmonics (the study's road), tabulated at 2 cm over the
  // stretch the tyres cover, as PreparedCase::road does.
  road::RoughnessSpec grade_b;
  auto tabulated = std::make_shared<road::SampledProfile>(
      std::make_shared<road::HarmonicProfile>(grade_b), t.start_x - 20.0, t.start_x + 100.0, 0.02);
  f->road = std::make_shared<road::RoadSurface>(tabulated, std::vector<road::Feature>{}, 0.0);
  for (unsigned seed = 1; seed < kMaxMembers; ++seed) {
    road::RoughnessSpec other = grade_b;
    other.seed = grade_b.seed + seed;
    // Tabulated by inverse FFTs as PreparedCase::road does (the same Hermite reading).
    auto table = road::tabulate_by_fft(std::make_shared<road::HarmonicProfile>(other),
                                       t.start_x - 20.0, t.start_x + 100.0, 0.02);
    f->more_roads.push_back(
        std::make_shared<road::RoadSurface>(table, std::vector<road::Feature>{}, 0.0));
  }

  // The time step rule of run_case.cpp: 20 steps per period of the highest frequency to resolve.
  coupling::VbiSystem probe(f->bridge.model, f->bridge.deck, *f->modal, {t}, f->road);
  f->dt = 1.0 / (20.0 * std::max(f_high, probe.highest_vehicle_frequency_hz()));

  warm_up(*f, *f->modal);
  warm_up(*f, *f->full);
  fmt::print(stderr, "arch: {} reduced DOFs, {} modes (highest {:.2f} Hz), dt = {:.4g} s\n",
             f->system.reduced_size(), f->modes, f_high, f->dt);
  cached = std::move(f);
  return *cached;
}

void run_steps(benchmark::State& state, coupling::BridgeRepresentation& bridge, long steps) {
  Fixture& f = fixture();
  double seconds = 0, cpu_seconds = 0;
  auto thread_cpu = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  for (auto _ : state) {
    state.PauseTiming();
    coupling::VbiSystem sys(f.bridge.model, f.bridge.deck, bridge, {f.truck}, f.road);
    Eigen::VectorXd d0 = Eigen::VectorXd::Zero(sys.size()), v0 = d0;
    d0.tail(f.truck.assembled.size()) = sys.equilibrium_state(0.0);
    state.ResumeTiming();
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = thread_cpu();
    integration::integrate(sys, integration::NewmarkParameters::average_acceleration(),
                           {0.0, f.dt, steps}, d0, v0, {});
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cpu_seconds += thread_cpu() - cpu_start;
    benchmark::DoNotOptimize(sys.tyre_states());
  }
  state.counters["us_per_step"] =
      1e6 * seconds / static_cast<double>(steps * static_cast<long>(state.iterations()));
  // On a shared machine the wall time includes waiting for a core; this thread's CPU
  // time per step does not (the modal step is single-threaded).
  state.counters["cpu_us_per_step"] =
      1e6 * cpu_seconds / static_cast<double>(steps * static_cast<long>(state.iterations()));
  state.counters["bridge_coords"] = bridge.size();
  state.counters["fe_dofs"] = f.system.reduced_size();
}

#ifdef VBI_BENCH_LOCKSTEP
// state.range(0) realisations (the fixture's road and further seeds) in lockstep
// (coupling::VbiGroup, integrate_lockstep), as run_realisations integrates a case's group:
// the per-realisation cost of a step, to set against BM_StepsModal's.
void BM_StepsModalLockstep(benchmark::State& state) {
  Fixture& f = fixture();
  const auto members = static_cast<std::size_t>(state.range(0));
  std::vector<std::shared_ptr<const road::Profile>> roads{f.road};
  for (std::size_t k = 1; k < members; ++k) roads.push_back(f.more_roads[k - 1]);
  double seconds = 0, cpu_seconds = 0;
  auto thread_cpu = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  for (auto _ : state) {
    state.PauseTiming();
    coupling::VbiGroup group(f.bridge.model, f.bridge.deck, *f.modal, {f.truck}, roads);
    std::vector<Eigen::VectorXd> d0, v0;
    for (std::size_t k = 0; k < members; ++k) {
      const auto& sys = group.member(static_cast<int>(k));
      d0.push_back(Eigen::VectorXd::Zero(sys.size()));
      v0.push_back(d0.back());
      d0.back().tail(f.truck.assembled.size()) = sys.equilibrium_state(0.0);
    }
    const std::vector<std::vector<integration::Subscription>> observers(members);
    state.ResumeTiming();
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = thread_cpu();
    auto errors = integration::integrate_lockstep(
        group, integration::NewmarkParameters::average_acceleration(), {0.0, f.dt, kModalSteps}, d0,
        v0, observers);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cpu_seconds += thread_cpu() - cpu_start;
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    benchmark::DoNotOptimize(group.member(0).tyre_states());
  }
  const double realisation_steps =
      static_cast<double>(kModalSteps * static_cast<long>(members) * state.iterations());
  state.counters["us_per_step"] = 1e6 * seconds / realisation_steps;
  state.counters["cpu_us_per_step"] = 1e6 * cpu_seconds / realisation_steps;
  state.counters["members"] = static_cast<double>(members);
  state.counters["bridge_coords"] = f.modal->size();
}
#endif

void BM_StepsModal(benchmark::State& state) { run_steps(state, *fixture().modal, kModalSteps); }
void BM_StepsFull(benchmark::State& state) { run_steps(state, *fixture().full, kFullSteps); }

}  // namespace

// Wall time per step (us_per_step); the CPU column is the whole process.
BENCHMARK(BM_StepsModal)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(repetitions());
#ifdef VBI_BENCH_LOCKSTEP
// Per realisation-step (us_per_step, cpu_us_per_step): the group's time over members x steps.
BENCHMARK(BM_StepsModalLockstep)
    ->Arg(1)
    ->Arg(2)
    ->Arg(5)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(repetitions());
#endif
BENCHMARK(BM_StepsFull)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(repetitions());

BENCHMARK_MAIN();
