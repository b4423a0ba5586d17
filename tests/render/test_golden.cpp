// Visual regression: small fixed scenes rendered with the OSMesa backend at low
// resolution, compared with tests/golden/NAME.png under per-test tolerances.
// Regenerate (after checking the new images by eye):
//   VBI_UPDATE_GOLDENS=1 ctest --test-dir BUILD -L golden
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "scenes.h"
#include "vbi/render/layout.h"
#include "vbi/render/png.h"
#include "vbi/render/renderer.h"

namespace vbi::render {
namespace {

namespace fs = std::filesystem;
using testing::make_arch_scene;
using testing::make_box_vehicle;
using testing::make_frame;

struct Tolerance {
  int channel = 24;      ///< a pixel differs when any channel differs by more (0..255)
  double share = 0.005;  ///< largest share of differing pixels that still passes (0..1)
};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void check_golden(const std::string& name, const Image& actual, Tolerance tol) {
  const fs::path golden = fs::path(VBI_TEST_SOURCE_DIR) / "tests" / "golden" / (name + ".png");
  const fs::path out_dir = fs::path(VBI_TEST_BINARY_DIR) / "golden-output";
  const fs::path actual_path = out_dir / (name + ".actual.png");
  const fs::path diff_path = out_dir / (name + ".diff.png");
  const fs::path summary_path = out_dir / (name + ".summary.json");
  std::error_code ec;
  for (const auto& p : {actual_path, diff_path, summary_path}) fs::remove(p, ec);

  if (const char* update = std::getenv("VBI_UPDATE_GOLDENS");
      update != nullptr && std::string(update) == "1") {
    write_png(golden, actual);
    std::cout << "updated golden " << golden.string() << "\n";
    return;
  }
  const std::string regenerate =
      fmt::format("VBI_UPDATE_GOLDENS=1 ctest --test-dir {} -L golden", VBI_TEST_BINARY_DIR);
  if (!fs::exists(golden)) {
    write_png(actual_path, actual);
    std::ofstream(summary_path) << fmt::format(
        "{{\"test\": {}, \"status\": \"missing\", \"golden\": {}, \"actual\": {}}}\n",
        json_string(name), json_string(golden.string()), json_string(actual_path.string()));
    FAIL() << "MISSING GOLDEN " << golden.string()
           << " (not a mismatch: there is nothing to compare with).\n"
           << "  actual image: " << actual_path.string() << "\n"
           << "  look at it, then create the golden with: " << regenerate;
  }
  const Image expected = read_png(golden);
  const ImageDifference d = compare_images(actual, expected, tol.channel);
  if (d.same_size && d.differing_share <= tol.share) return;
  write_png(actual_path, actual);
  const Image diff = difference_image(actual, expected, tol.channel);
  if (diff.width > 0) write_png(diff_path, diff);
  std::ofstream(summary_path) << fmt::format(
      "{{\"test\": {}, \"status\": \"mismatch\", \"same_size\": {}, "
      "\"largest_channel_difference\": {}, "
      "\"differing_pixels\": {}, \"differing_share\": {:.6f}, \"tolerance\": {{\"channel\": {}, "
      "\"share\": {}}}, "
      "\"golden\": {}, \"actual\": {}, \"diff\": {}}}\n",
      json_string(name), d.same_size, d.largest_channel_difference, d.differing_pixels,
      d.differing_share, tol.channel, tol.share, json_string(golden.string()),
      json_string(actual_path.string()), json_string(diff.width > 0 ? diff_path.string() : ""));
  FAIL() << "GOLDEN MISMATCH " << name << ": " << d.differing_pixels << " pixels ("
         << 100 * d.differing_share << " %, allowed " << 100 * tol.share
         << " %) differ by more than " << tol.channel << "; largest channel difference "
         << d.largest_channel_difference << (d.same_size ? "" : "; sizes differ")
         << "\n  actual:  " << actual_path.string() << "\n  diff:    " << diff_path.string()
         << "\n  summary: " << summary_path.string()
         << "\n  if the change is intended, regenerate with: " << regenerate;
}

RenderSettings settings(int w, int h, const char* camera, int msaa = 4) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.camera = camera;
  s.msaa = msaa;
  s.deck_colour_range_m = 0.03;
  return s;
}

// The amplification is resolved as the simulation would: automatically from the
// largest displacement (0.02 + 0.01 m on a 40 m span -> 50).
double amplification(const testing::ArchScene& scene) {
  return automatic_amplification(scene.model, scene.deflection(0.02, 0.01).cwiseAbs().maxCoeff());
}

TEST(Golden, ArchThreeQuarterWithVehicle) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  Renderer r(scene.model, scene.deck, settings(320, 180, "three-quarter"), amplification(scene));
  ASSERT_DOUBLE_EQ(r.amplification(), 50.0);
  const Image img =
      r.render(make_frame(scene, car, 22, -2, 1, 0.02, 0.01, car.dofs(-0.012, 0.002, 0.001)));
  check_golden("arch_three_quarter_320x180", img, {24, 0.005});
}

TEST(Golden, ArchElevation) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  Renderer r(scene.model, scene.deck, settings(320, 180, "elevation"), amplification(scene));
  const Image img =
      r.render(make_frame(scene, car, 12, -2, 1, 0.02, 0.01, car.dofs(-0.008, 0.0, 0.002)));
  check_golden("arch_elevation_320x180", img, {24, 0.005});
}

TEST(Golden, FollowCameraWithSeparateVehicleFactor) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  auto s = settings(320, 180, "follow");
  s.vehicle_amplification = 10;
  Renderer r(scene.model, scene.deck, s, amplification(scene));
  const Image img =
      r.render(make_frame(scene, car, 14, -2, 1, 0.02, 0.01, car.dofs(-0.015, 0.01, 0.006)));
  check_golden("arch_follow_320x180", img, {24, 0.005});
}

TEST(Golden, DeckCloseUpVehicleDrivingBack) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  Renderer r(scene.model, scene.deck, settings(320, 180, "deck-close-up"), amplification(scene));
  const Image img =
      r.render(make_frame(scene, car, 26, 2, -1, 0.02, 0.01, car.dofs(-0.01, -0.002, 0.001)));
  check_golden("arch_deck_close_up_320x180", img, {24, 0.005});
}

TEST(Golden, UndeformedWithoutMultisampling) {
  const auto scene = make_arch_scene();
  Renderer r(scene.model, scene.deck, settings(160, 90, "three-quarter", 1), 1.0);
  FrameState f;
  f.title = "undeformed";
  const Image img = r.render(f);
  check_golden("arch_undeformed_160x90_nomsaa", img, {24, 0.01});
}

// A deflection history at midspan for the strip: the quasi-static influence line of a
// load crossing at 20 m/s (a half-sine over the 2 s on the span) with a 2.5 Hz
// free vibration after it; amplitude `sag` (m).
std::shared_ptr<std::vector<ProbeTrace>> midspan_trace(const std::string& label, double sag) {
  auto traces = std::make_shared<std::vector<ProbeTrace>>(1);
  auto& t = traces->front();
  t.label = label;
  for (int k = 0; k <= 300; ++k) {
    const double time = 0.01 * k;
    const double w = time < 2.0 ? -sag * std::sin(3.14159265358979 * time / 2.0)
                                : -0.2 * sag * std::sin(2 * 3.14159265358979 * 2.5 * (time - 2.0)) *
                                      std::exp(-(time - 2.0));
    t.time_s.push_back(time);
    t.deflection_m.push_back(w);
    if (std::abs(w) > std::abs(t.peak_m)) t.peak_m = w, t.peak_time_s = time;
  }
  return traces;
}

FrameState annotated_frame(const testing::ArchScene& scene, const testing::BoxVehicle& car,
                           double x) {
  FrameState f = make_frame(scene, car, x, -2, 1, 0.02, 0.01, car.dofs(-0.012, 0.002, 0.001));
  f.probe_name = "midspan";
  f.probe_xy = Eigen::Vector2d(20, 0);
  f.traces = midspan_trace("test arch 40 m", 0.02);
  return f;
}

// The new look of an animation frame: wide shot, probe marker, strip with cursor and
// the mm colour bar as its axis, picture-in-picture truck, the case's peak printed.
TEST(Golden, WideShotWithStripProbeAndInset) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  auto s = settings(320, 180, "three-quarter");
  s.strip = true;
  s.inset = true;
  s.vehicle_amplification = 10;
  Renderer r(scene.model, scene.deck, s, amplification(scene));
  check_golden("arch_wide_strip_inset_320x180", r.render(annotated_frame(scene, car, 22)),
               {24, 0.005});
}

TEST(Golden, TrackingCamera) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  auto s = settings(320, 180, "tracking");
  s.vehicle_amplification = 10;
  Renderer r(scene.model, scene.deck, s, amplification(scene));
  auto f = annotated_frame(scene, car, 18);
  f.note = "still at the peak deflection";
  check_golden("arch_tracking_320x180", r.render(f), {24, 0.005});
}

// Side by side: two full-width panels stacked, one colour bar (the lower strip's axis),
// both histories in the strip, long titles cut to one line.
TEST(Golden, SideBySideStackedPanels) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  auto base = settings(320, 240, "three-quarter");
  base.vehicle_amplification = 10;
  const auto [top_s, bottom_s] = stacked_panel_settings(base);
  Renderer top(scene.model, scene.deck, top_s, amplification(scene));
  Renderer bottom(scene.model, scene.deck, bottom_s, amplification(scene));
  auto a = annotated_frame(scene, car, 16);
  a.title = "Original bridge with a long label that cannot fit on one line";
  auto b = make_frame(scene, car, 16, -2, 1, 0.012, 0.006, car.dofs(-0.008, 0.001, 0.001));
  b.title = "Reinforced bridge";
  b.probe_name = "midspan";
  b.probe_xy = Eigen::Vector2d(20, 0);
  auto both = midspan_trace("Reinforced bridge", 0.012);
  both->push_back(midspan_trace("Original bridge", 0.02)->front());
  b.traces = both;
  const Image img = stack_vertically(top.render(a), bottom.render(b));
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);
  check_golden("arch_side_by_side_320x240", img, {24, 0.005});
}

TEST(Golden, FramesAreDeterministic) {
  // Same input, same pixels: exact equality is the property under test here.
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  Renderer a(scene.model, scene.deck, settings(160, 90, "three-quarter"), 50);
  Renderer b(scene.model, scene.deck, settings(160, 90, "three-quarter"), 50);
  const auto f = make_frame(scene, car, 22, -2, 1, 0.02, 0.01, car.dofs(-0.012, 0.002, 0.001));
  const Image first = a.render(f);
  EXPECT_EQ(first.rgba, a.render(f).rgba);
  EXPECT_EQ(first.rgba, b.render(f).rgba);
}

// An engine handed on through a pool draws exactly what a fresh one draws, whatever the
// renderer before it drew (another camera, the strip's scissor, another glyph atlas).
TEST(Golden, EngineFromAPoolDrawsTheSameBytesAsAFreshOne) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  const auto f = annotated_frame(scene, car, 22);
  auto tracking = settings(160, 90, "tracking");
  tracking.strip = true;
  tracking.title_lines = 1;
  const auto wide = settings(160, 90, "three-quarter");
  Image fresh;
  {
    Renderer r(scene.model, scene.deck, wide, 50);
    fresh = r.render(f);
  }
  EnginePool pool;
  {
    Renderer first(scene.model, scene.deck, tracking, 80, &pool);
    first.render(f);
  }
  Renderer second(scene.model, scene.deck, wide, 50, &pool);
  EXPECT_EQ(pool.made(), 1);  // the second renderer took the first one's engine
  EXPECT_EQ(second.render(f).rgba, fresh.rgba);
}

// A fixed camera's water, roads and sky are drawn once and copied into later frames
// (Mesh::background_end): every frame must still be exactly what a fresh engine draws, and
// another camera or light must not see the kept picture.
TEST(Golden, KeptBackgroundDrawsTheSameBytesAsAFreshEngine) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  const auto wide = settings(160, 90, "three-quarter");
  const auto f1 = make_frame(scene, car, 12, -2, 1, 0.02, 0.01, car.dofs(-0.012, 0.002, 0.001));
  const auto f2 = make_frame(scene, car, 28, -2, 1, -0.01, 0.02, car.dofs(0.004, -0.001, 0.0));
  Image fresh2, fresh_close;
  {
    Renderer r(scene.model, scene.deck, wide, 50);
    fresh2 = r.render(f2);
  }
  auto close = settings(160, 90, "elevation");
  {
    Renderer r(scene.model, scene.deck, close, 50);
    fresh_close = r.render(f1);
  }
  EnginePool pool;
  {
    Renderer kept(scene.model, scene.deck, wide, 50, &pool);
    const Image first = kept.render(f1);           // draws the background
    EXPECT_EQ(kept.render(f2).rgba, fresh2.rgba);  // copies it
    EXPECT_NE(first.rgba, fresh2.rgba);            // (the frames do differ)
  }
  Renderer other(scene.model, scene.deck, close, 50, &pool);
  EXPECT_EQ(pool.made(), 1);
  EXPECT_EQ(other.render(f1).rgba, fresh_close.rgba);
}

// The strip's axes and curves are kept with the background (DrawList::overlay_kept_*):
// a frame drawn after another one, at a different time (the cursor moves) and truck
// position, has the bytes of the same frame drawn first by a fresh renderer; a different
// history (a new curve) is not taken from the kept picture.
TEST(Golden, KeptStripDrawsTheSameBytesAsAFreshEngine) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  auto s = settings(320, 180, "three-quarter");
  s.strip = true;
  auto f1 = annotated_frame(scene, car, 12);
  auto f2 = annotated_frame(scene, car, 28);
  f1.time_s = 0.6;
  f2.time_s = 1.4;
  auto f3 = f2;
  f3.traces = midspan_trace("test arch 40 m", 0.01);
  Image fresh2, fresh3;
  {
    Renderer r(scene.model, scene.deck, s, amplification(scene));
    fresh2 = r.render(f2);
  }
  {
    Renderer r(scene.model, scene.deck, s, amplification(scene));
    fresh3 = r.render(f3);
  }
  Renderer kept(scene.model, scene.deck, s, amplification(scene));
  const Image first = kept.render(f1);
  EXPECT_EQ(kept.render(f2).rgba, fresh2.rgba);
  EXPECT_NE(first.rgba, fresh2.rgba);
  EXPECT_EQ(kept.render(f3).rgba, fresh3.rgba);
  EXPECT_NE(fresh2.rgba, fresh3.rgba);
}

// Two renderers' frames queued together (submit, submit, collect, collect: how the
// side-by-side panels are drawn) have the bytes of each drawn on its own, inset included.
TEST(Golden, SubmittedFramesCollectTheSameBytesAsRender) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  auto a = settings(320, 180, "three-quarter");
  a.strip = true;
  a.inset = true;
  auto b = settings(320, 180, "elevation");
  const auto fa = annotated_frame(scene, car, 12);
  const auto fb = annotated_frame(scene, car, 28);
  Renderer ra(scene.model, scene.deck, a, amplification(scene));
  Renderer rb(scene.model, scene.deck, b, amplification(scene));
  const Image alone_a = ra.render(fa), alone_b = rb.render(fb);
  ra.submit(fb);
  rb.submit(fa);
  const Image queued_a = ra.collect(), queued_b = rb.collect();
  ra.submit(fa);
  rb.submit(fb);
  EXPECT_EQ(ra.collect().rgba, alone_a.rgba);
  EXPECT_EQ(rb.collect().rgba, alone_b.rgba);
  EXPECT_NE(queued_a.rgba, alone_a.rgba);  // the frames in between were other ones
  EXPECT_NE(queued_b.rgba, alone_b.rgba);
}

}  // namespace
}  // namespace vbi::render
