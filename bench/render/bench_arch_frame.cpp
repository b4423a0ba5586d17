// The cost of one frame of the default study as vbi run draws it: the study's own arch
// bridge (scenes/shenyang-arch/original.toml, 20,292 DOFs) at the study's frame settings
// (960x540, 4x MSAA, strip, probe marker and truck inset), split into its stages.
// The deflection is prescribed (a half-sine sag over the main span), so no modal analysis
// is needed; the vehicle is the small test box on two axles. Run e.g.
//   bench_render --benchmark_filter=Arch --benchmark_repetitions=5
//                --benchmark_report_aggregates_only=true
// Counters: triangles drawn per frame, PNG bytes.
#include <benchmark/benchmark.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>

#include "scenes.h"
#include "vbi/render/png.h"
#include "vbi/render/renderer.h"
#include "vbi/simulation/scene_input.h"

namespace {

using namespace vbi::render;

struct ArchFrame {
  vbi::simulation::StudySpec study = vbi::simulation::load_study(
      std::filesystem::path(VBI_SOURCE_DIR) / "scenes" / "shenyang-arch" / "original.toml");
  const vbi::bridges::GeneratedBridge& bridge = *study.cases.front().bridge;
  testing::BoxVehicle car = testing::make_box_vehicle();
  FrameState frame;

  ArchFrame() {
    const auto& m = bridge.model;
    const auto& d = bridge.deck;
    // A 3 mm sag (as in the study) over the 148 m main span centred on the probe.
    const double xc = bridge.probes.empty() ? 0.5 * (d.x_start + d.x_end) : bridge.probes[0].x;
    const double x0 = xc - 74, x1 = xc + 74;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m.dof_count());
    for (std::size_t n = 0; n < m.nodes.size(); ++n) {
      const double x = m.nodes[n].position.x();
      if (x <= x0 || x >= x1) continue;
      const double s = std::numbers::pi * (x - x0) / (x1 - x0);
      u[6 * static_cast<Eigen::Index>(n) + 2] = -0.003 * std::sin(s);
      u[6 * static_cast<Eigen::Index>(n) + 4] =
          0.003 * std::numbers::pi / (x1 - x0) * std::cos(s);  // -dw/dx about +Y
    }
    frame.time_s = 12.0;
    frame.title = study.cases.front().label;
    frame.speed_m_s = 16.7;
    frame.bridge_displacement = u;
    VehicleFrame vf;
    vf.model = &car.model;
    vf.assembled = &car.assembled;
    vf.reference_position =
        Eigen::Vector3d(xc + 3, bridge.lanes.empty() ? 0.0 : bridge.lanes[0].y, d.surface_z_offset);
    vf.dofs = car.dofs(-0.004, 0.001, 0.0005);
    frame.vehicles.push_back(vf);
    auto traces = std::make_shared<std::vector<ProbeTrace>>(1);
    for (int k = 0; k <= 24000; ++k) {
      const double t = 0.001 * k;
      traces->front().time_s.push_back(t);
      traces->front().deflection_m.push_back(-0.003 * std::sin(std::numbers::pi * t / 24.0));
    }
    traces->front().peak_m = -0.003;
    traces->front().peak_time_s = 12;
    frame.traces = traces;
    frame.probe_name = "main-span-centre";
    frame.probe_xy = Eigen::Vector2d(xc, bridge.probes.empty() ? 0.0 : bridge.probes[0].y);
  }
  RenderSettings settings(const char* backend = "osmesa") const {
    RenderSettings s;
    s.backend = backend;
    s.width = 960;
    s.height = 540;
    s.msaa = 4;
    s.strip = true;
    s.inset = true;
    s.deck_colour_range_m = 0.004;
    s.vehicle_amplification = 10;
    return s;
  }
};

ArchFrame& arch() {
  static ArchFrame f;
  return f;
}

Renderer& arch_renderer() {
  static Renderer r(arch().bridge.model, arch().bridge.deck, arch().settings(), 2000);
  static const bool warm = (r.draw(arch().frame), true);  // shader variants compiled
  (void)warm;
  return r;
}

void BM_ArchBuildGeometry(benchmark::State& state) {
  auto& r = arch_renderer();
  std::size_t triangles = 0;
  for (auto _ : state) {
    auto list = r.build(arch().frame);
    triangles = list.mesh.triangle_count();
    benchmark::DoNotOptimize(list);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}
// range(0): MSAA samples, range(1): 1 with the truck inset (a second draw), 0 without;
// range(2): 0 at 960x540, 1 at 1920x1080, 2 at 480x270.
void BM_ArchDraw(benchmark::State& state) {
  auto s = arch().settings();
  s.msaa = static_cast<int>(state.range(0));
  s.inset = state.range(1) == 1;
  if (state.range(2) == 1) s.width = 1920, s.height = 1080;
  if (state.range(2) == 2) s.width = 480, s.height = 270;
  Renderer r(arch().bridge.model, arch().bridge.deck, s, 2000);
  r.draw(arch().frame);  // llvmpipe compiles its shader variants on the first draw
  for (auto _ : state) r.draw(arch().frame);
}
void BM_ArchReadBack(benchmark::State& state) {
  auto& r = arch_renderer();
  r.draw(arch().frame);
  for (auto _ : state) benchmark::DoNotOptimize(r.read_back());
}
void BM_ArchPng(benchmark::State& state) {
  auto& r = arch_renderer();
  const Image img = r.render(arch().frame);
  const auto path = std::filesystem::temp_directory_path() / "vbi_bench_arch_frame.png";
  for (auto _ : state) write_png(path, img);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
// What one TBB worker does per frame in vbi run: render (with the inset) and write.
void BM_ArchFullFrame(benchmark::State& state) {
  auto& r = arch_renderer();
  const auto path = std::filesystem::temp_directory_path() / "vbi_bench_arch_full.png";
  for (auto _ : state) write_png(path, r.render(arch().frame));
  std::filesystem::remove(path);
}
// 16 arch frames (render with the inset, PNG) over range(0) TBB workers, one renderer per
// worker made once, as media::render_outputs does; frames_per_s is the wall-clock rate.
void BM_ArchFramesOverCores(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  constexpr int kFrames = 16;
  tbb::enumerable_thread_specific<std::optional<Renderer>> renderers;
  const auto dir = std::filesystem::temp_directory_path() / "vbi_bench_arch_frames";
  // Renderers are made (and their shaders compiled) before timing starts.
  tbb::parallel_for(0, 2 * threads, [&](int) {
    auto& r = renderers.local();
    if (!r) r.emplace(arch().bridge.model, arch().bridge.deck, arch().settings(), 2000.0);
    r->draw(arch().frame);
  });
  for (auto _ : state) {
    tbb::parallel_for(0, kFrames, [&](int k) {
      auto& r = renderers.local();
      if (!r) r.emplace(arch().bridge.model, arch().bridge.deck, arch().settings(), 2000.0);
      write_png(dir / ("frame_" + std::to_string(k) + ".png"), r->render(arch().frame));
    });
  }
  std::filesystem::remove_all(dir);
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kFrames, benchmark::Counter::kIsRate);
}
// A renderer's start-up and its first frame: copying the model, preparing members, an
// OSMesa context with its shaders compiled, and llvmpipe's JIT of the shader variants that
// the first draw needs (paid per worker and per still).
void BM_ArchFirstFrame(benchmark::State& state) {
  for (auto _ : state) {
    Renderer r(arch().bridge.model, arch().bridge.deck, arch().settings(), 2000);
    benchmark::DoNotOptimize(r.render(arch().frame));
  }
}
// A renderer's start-up: copying the model, preparing members, an OSMesa context with
// its shaders compiled (paid per worker and per still).
void BM_ArchRendererSetup(benchmark::State& state) {
  for (auto _ : state) {
    Renderer r(arch().bridge.model, arch().bridge.deck, arch().settings(), 2000);
    benchmark::DoNotOptimize(&r);
  }
}

// Process CPU time (every llvmpipe thread included) is the column that matters on a
// shared machine: the frames run two at a time on two cores, so wall ~ CPU / 2.
BENCHMARK(BM_ArchBuildGeometry)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ArchDraw)
    ->Args({4, 1, 0})
    ->Args({4, 0, 0})
    ->Args({1, 1, 0})
    ->Args({2, 0, 0})
    ->Args({1, 0, 0})
    ->Args({1, 0, 1})
    ->Args({4, 0, 2})
    ->Args({1, 0, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_ArchReadBack)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ArchPng)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ArchFullFrame)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_ArchFramesOverCores)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(2);
BENCHMARK(BM_ArchFirstFrame)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_ArchRendererSetup)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
