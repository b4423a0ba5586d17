// Frame rate of the OSMesa renderer at 1280x720 with 4x MSAA on the small test
// arch (bridge, vehicle, text), split into its three stages. Run e.g.
//   bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "scenes.h"
#include "vbi/render/png.h"
#include "vbi/render/renderer.h"

namespace {

using namespace vbi::render;

struct Fixture {
  testing::ArchScene scene = testing::make_arch_scene();
  testing::BoxVehicle car = testing::make_box_vehicle();
  Renderer renderer;
  FrameState frame;
  explicit Fixture(int msaa)
      : renderer(scene.model, scene.deck, settings(msaa), 50),
        frame(testing::make_frame(scene, car, 22, -2, 1, 0.02, 0.01,
                                  car.dofs(-0.012, 0.002, 0.001))) {}
  static RenderSettings settings(int msaa) {
    RenderSettings s;
    s.width = 1280;
    s.height = 720;
    s.msaa = msaa;
    return s;
  }
};

Fixture& fixture(int msaa = 4) {
  static Fixture four(4);
  if (msaa == 4) return four;
  static Fixture one(1);
  return one;
}

// Building the geometry on the CPU (interpolating the deformed shape, text layout).
void BM_BuildGeometry(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.build(f.frame));
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// Geometry plus rasterisation by llvmpipe into the 4x MSAA framebuffer, resolve included.
void BM_Draw(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) f.renderer.draw(f.frame);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// The same without multisampling, to show what 4x MSAA costs.
void BM_DrawNoMsaa(benchmark::State& state) {
  auto& f = fixture(1);
  for (auto _ : state) f.renderer.draw(f.frame);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// glReadPixels of the resolved frame and the row flip.
void BM_ReadBack(benchmark::State& state) {
  auto& f = fixture();
  f.renderer.draw(f.frame);
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.read_back());
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// libpng encoding and the atomic write of one frame.
void BM_PngEncode(benchmark::State& state) {
  auto& f = fixture();
  f.renderer.draw(f.frame);
  const Image img = f.renderer.read_back();
  const auto path = std::filesystem::temp_directory_path() / "vbi_bench_render_frame.png";
  for (auto _ : state) write_png(path, img);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// The whole frame: draw, read back, write the PNG.
void BM_FullFrame(benchmark::State& state) {
  auto& f = fixture();
  const auto path = std::filesystem::temp_directory_path() / "vbi_bench_render_full.png";
  for (auto _ : state) write_png(path, f.renderer.render(f.frame));
  std::filesystem::remove(path);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The study's frame as vbi run draws it: 960x540, 4x MSAA, with the strip (a 3000-point
// history), the probe marker and the picture-in-picture truck (a second 288x162 draw);
// range(0) = 1 with the inset and strip, 0 without (the plain look, for their cost).
RenderSettings study_settings(bool annotated) {
  RenderSettings s;
  s.width = 960;
  s.height = 540;
  s.msaa = 4;
  s.strip = annotated;
  s.inset = annotated;
  s.deck_colour_range_m = 0.03;
  s.vehicle_amplification = 10;
  return s;
}
FrameState study_frame(const testing::ArchScene& scene, const testing::BoxVehicle& car, double x) {
  FrameState f =
      testing::make_frame(scene, car, x, -2, 1, 0.02, 0.01, car.dofs(-0.012, 0.002, 0.001));
  auto traces = std::make_shared<std::vector<ProbeTrace>>(1);
  for (int k = 0; k <= 3000; ++k) {
    traces->front().time_s.push_back(0.001 * k);
    traces->front().deflection_m.push_back(-0.02 * std::sin(3.14159265358979 * 0.001 * k / 3.0));
  }
  f.traces = traces;
  f.probe_name = "midspan";
  f.probe_xy = Eigen::Vector2d(20, 0);
  return f;
}
void BM_StudyFrame(benchmark::State& state) {
  auto scene = testing::make_arch_scene();
  auto car = testing::make_box_vehicle();
  Renderer r(scene.model, scene.deck, study_settings(state.range(0) == 1), 50);
  const FrameState f = study_frame(scene, car, 22);
  const auto path = std::filesystem::temp_directory_path() / "vbi_bench_render_study.png";
  for (auto _ : state) write_png(path, r.render(f));
  std::filesystem::remove(path);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// 24 annotated study frames (draw, read-back, PNG) spread over range(0) TBB workers, one
// renderer (one OSMesa context) per worker, as media::render_outputs does; frames_per_s is
// the wall-clock rate.
void BM_FramesOverCores(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  auto scene = testing::make_arch_scene();
  auto car = testing::make_box_vehicle();
  constexpr int kFrames = 24;
  std::vector<FrameState> frames;
  for (int k = 0; k < kFrames; ++k) frames.push_back(study_frame(scene, car, 2 + 1.5 * k));
  tbb::enumerable_thread_specific<std::optional<Renderer>> renderers;
  const auto dir = std::filesystem::temp_directory_path() / "vbi_bench_render_frames";
  for (auto _ : state) {
    tbb::parallel_for(0, kFrames, [&](int k) {
      auto& r = renderers.local();
      if (!r) r.emplace(scene.model, scene.deck, study_settings(true), 50.0);
      write_png(dir / ("frame_" + std::to_string(k) + ".png"), r->render(frames[k]));
    });
  }
  std::filesystem::remove_all(dir);
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kFrames, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_StudyFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FramesOverCores)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);
BENCHMARK(BM_BuildGeometry)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Draw)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DrawNoMsaa)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadBack)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PngEncode)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
