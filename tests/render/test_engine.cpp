#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "scenes.h"
#include "vbi/core/error.h"
#include "vbi/render/camera.h"
#include "vbi/render/engine.h"
#include "vbi/render/renderer.h"

namespace vbi::render {
namespace {

using testing::make_arch_scene;
using testing::make_box_vehicle;
using testing::make_frame;

RenderSettings null_settings() {
  RenderSettings s;
  s.width = 160;
  s.height = 90;
  s.backend = "null";
  return s;
}

TEST(Engine, UnknownBackendListsTheKnownOnes) {
  try {
    make_engine("vulkan", {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'vulkan'"), std::string::npos) << what;
    EXPECT_NE(what.find("osmesa, null"), std::string::npos) << what;
  }
}

TEST(Engine, NullBackendCountsAndReturnsAFrameOfTheRightSize) {
  auto engine = make_engine("null", {64, 32, 4});
  DrawList list;
  list.mesh.vertices.resize(3);
  list.mesh.indices = {0, 1, 2};
  list.overlay.resize(6);
  engine->draw(list);
  const Image img = engine->read_back();
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(img.height, 32);
  const auto& stats = null_engine_stats(*engine);
  EXPECT_EQ(stats.frames, 1);
  EXPECT_EQ(stats.last_triangles, 1u);
  EXPECT_EQ(stats.last_overlay_vertices, 6u);
}

TEST(Renderer, UnknownCameraAndBadSettingsAreInputErrors) {
  const auto scene = make_arch_scene();
  auto s = null_settings();
  s.camera = "birds-eye";
  EXPECT_THROW(Renderer(scene.model, scene.deck, s, 10), InputError);
  s = null_settings();
  s.backend = "metal";
  EXPECT_THROW(Renderer(scene.model, scene.deck, s, 10), InputError);
  s = null_settings();
  EXPECT_THROW(Renderer(scene.model, scene.deck, s, 0), InputError);
  s.msaa = 0;
  EXPECT_THROW(Renderer(scene.model, scene.deck, s, 10), InputError);
}

TEST(Renderer, WrongDisplacementSizeIsAnInputError) {
  const auto scene = make_arch_scene();
  Renderer r(scene.model, scene.deck, null_settings(), 10);
  FrameState f;
  f.bridge_displacement = Eigen::VectorXd::Zero(7);
  EXPECT_THROW(r.render(f), InputError);
  f.bridge_displacement.resize(0);
  VehicleFrame v;  // no model
  f.vehicles.push_back(v);
  EXPECT_THROW(r.render(f), InputError);
}

TEST(Renderer, DeckMovesByTheAmplifiedDeflection) {
  // Mid-span of the slab top sits at girder level + surface offset; with a sag of
  // 0.02 m amplified 50 times the slab's top at mid-span must drop by 1.0 m.
  const auto scene = make_arch_scene();
  const double amp = 50;
  Renderer r(scene.model, scene.deck, null_settings(), amp);
  FrameState rest;
  FrameState bent;
  bent.bridge_displacement = scene.deflection(0.02, 0.0);
  const double surface = scene.deck_level + scene.deck.surface_z_offset;
  auto top_at_midspan = [&](const DrawList& list) {
    double z = -1e9;
    for (const auto& v : list.mesh.vertices)
      if (std::abs(v.position[0] - 20.0) < 1e-4 && std::abs(v.position[1]) < 1e-4 &&
          v.position[2] < surface + 0.01 && v.position[2] > surface - 2.0 && v.normal[2] > 0.9)
        z = std::max(z, static_cast<double>(v.position[2]));
    return z;
  };
  const double z_rest = top_at_midspan(r.build(rest));
  const double z_bent = top_at_midspan(r.build(bent));
  EXPECT_NEAR(z_rest, surface, 1e-4);
  EXPECT_NEAR(z_rest - z_bent, amp * 0.02, 1e-3);
}

TEST(Renderer, ColourRangeIsKeptFromTheFirstDeflectedFrame) {
  const auto scene = make_arch_scene();
  Renderer r(scene.model, scene.deck, null_settings(), 10);
  FrameState f;
  r.render(f);
  EXPECT_EQ(r.deck_colour_range(), 0.0);  // nothing to take from an undeformed frame
  f.bridge_displacement = scene.deflection(0.02, 0.0);
  r.render(f);
  EXPECT_NEAR(r.deck_colour_range(), 0.02, 1e-9);
  f.bridge_displacement = scene.deflection(0.05, 0.0);
  r.render(f);
  EXPECT_NEAR(r.deck_colour_range(), 0.02, 1e-9);  // fixed for the animation
  r.set_deck_colour_range(0.1);
  EXPECT_DOUBLE_EQ(r.deck_colour_range(), 0.1);
  EXPECT_THROW(r.set_deck_colour_range(-1), InputError);
}

TEST(Renderer, NullBackendDrawsBridgeVehicleAndOverlay) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  Renderer r(scene.model, scene.deck, null_settings(), 10);
  FrameState empty;
  r.render(empty);
  const auto bare = null_engine_stats(r.engine());
  const auto f = make_frame(scene, car, 20, -2, 1, 0.02, 0.005, car.dofs(-0.01, 0.002, 0.001));
  const Image img = r.render(f);
  const auto& with_vehicle = null_engine_stats(r.engine());
  EXPECT_EQ(img.width, 160);
  EXPECT_EQ(with_vehicle.frames, 2);
  EXPECT_GT(bare.last_triangles, 1000u);
  EXPECT_GT(with_vehicle.last_triangles, bare.last_triangles);  // the vehicle adds geometry
  EXPECT_GT(with_vehicle.last_overlay_vertices, 100u);          // text and colour bar
}

// The engine culls the back faces of everything from Mesh::solid_begin on, so each of
// those triangles must run counter-clockwise seen from outside: its winding normal points
// the way its vertices' (outward) normals do. Left-handed section frames (the tyres, the
// probe marker) and the start caps of sweeps are wound this way too; the picture would
// lose their faces otherwise.
TEST(Renderer, SolidsAreWoundCounterClockwiseSeenFromOutside) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  auto f = make_frame(scene, car, 20, -2, 1, 0.02, 0.005, car.dofs(-0.01, 0.002, 0.001));
  f.probe_name = "midspan";
  f.probe_xy = Eigen::Vector2d(20, scene.deck.lines.front().y);
  for (const char* camera : {"three-quarter", "tracking", "truck-close-up"}) {
    auto s = null_settings();
    s.camera = camera;
    Renderer r(scene.model, scene.deck, s, 10);
    const DrawList list = r.build(f);
    const auto& m = list.mesh;
    ASSERT_LT(m.solid_begin, m.indices.size()) << camera;
    long checked = 0, inward = 0;
    for (std::size_t t = m.solid_begin; t + 2 < m.indices.size(); t += 3) {
      Eigen::Vector3f p[3], n = Eigen::Vector3f::Zero();
      for (int k = 0; k < 3; ++k) {
        const auto& v = m.vertices[m.indices[t + k]];
        p[k] = Eigen::Vector3f(v.position[0], v.position[1], v.position[2]);
        n += Eigen::Vector3f(v.normal[0], v.normal[1], v.normal[2]);
      }
      const Eigen::Vector3f face = (p[1] - p[0]).cross(p[2] - p[0]);
      if (face.norm() < 1e-9f) continue;  // degenerate: no fragment either way
      ++checked;
      if (face.dot(n) <= 0) ++inward;
    }
    EXPECT_GT(checked, 500) << camera;
    EXPECT_EQ(inward, 0) << camera << ": " << inward << " of " << checked << " wound inward";
  }
}

// A fixed camera marks the water and roads as the background the engine may keep; one
// that follows the vehicle does not, and every frame draws them.
TEST(Renderer, OnlyAFixedCameraMarksAStaticBackground) {
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  const auto f = make_frame(scene, car, 20, -2, 1, 0.02, 0.005, car.dofs(-0.01, 0.002, 0.001));
  auto s = null_settings();
  s.camera = "three-quarter";
  Renderer wide(scene.model, scene.deck, s, 10);
  const auto a = wide.build(f).mesh;
  EXPECT_GT(a.background_end, 0u);
  EXPECT_LE(a.background_end, a.solid_begin);
  s.camera = "tracking";
  Renderer tracking(scene.model, scene.deck, s, 10);
  EXPECT_EQ(tracking.build(f).mesh.background_end, 0u);
}

TEST(Renderer, VehicleBodyBouncesWithTheVehicleFactor) {
  // A pure bounce b of the body (no deck deflection) moves every body vertex by
  // vehicle_amplification * b; the wheels stay on the road.
  const auto scene = make_arch_scene();
  const auto car = make_box_vehicle();
  auto s = null_settings();
  s.vehicle_amplification = 20;
  Renderer r(scene.model, scene.deck, s, 50);
  auto f0 = make_frame(scene, car, 20, -2, 1, 0.0, 0.0, car.dofs(0, 0, 0));
  auto f1 = make_frame(scene, car, 20, -2, 1, 0.0, 0.0, car.dofs(0.01, 0, 0));
  const auto l0 = r.build(f0), l1 = r.build(f1);
  ASSERT_EQ(l0.mesh.vertices.size(), l1.mesh.vertices.size());
  // The body colour is the first body's; find its highest vertex.
  auto roof = [](const DrawList& l) {
    double z = -1e9;
    for (const auto& v : l.mesh.vertices)
      if (v.colour[0] > 0.9f && v.colour[1] > 0.55f && v.colour[1] < 0.65f)
        z = std::max(z, double{v.position[2]});
    return z;
  };
  EXPECT_NEAR(roof(l1) - roof(l0), 20 * 0.01, 1e-4);
}

TEST(Renderer, LargestDeckDeflectionIsTheSagAtMidSpan) {
  // Pure sag w = -a sin(pi x / L): the largest |w| on the deck is a, at x = L/2.
  const auto scene = make_arch_scene();
  Renderer r(scene.model, scene.deck, null_settings(), 10);
  EXPECT_NEAR(r.largest_deck_deflection(scene.deflection(0.02, 0.0)), 0.02, 1e-9);
  EXPECT_THROW(r.largest_deck_deflection(Eigen::VectorXd::Zero(3)), InputError);
}

TEST(Renderer, LongTitlesStayClearOfTheColourBar) {
  const auto scene = make_arch_scene();
  auto s = null_settings();
  s.width = 640;
  s.height = 360;
  Renderer r(scene.model, scene.deck, s, 10);
  FrameState f;
  f.title = std::string(300, 'W');
  const auto list = r.build(f);
  // Without a probe or vehicles the overlays start with the text panel (six solid
  // vertices), its text (textured), then the colour-bar panel: the next six solid ones.
  float bar_left = 1e9f, text_right = 0, text_bottom = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    text_right = std::max(text_right, list.overlay[k].x);
    text_bottom = std::max(text_bottom, list.overlay[k].y);
  }
  std::size_t first = 6;
  while (first < list.overlay.size() && list.overlay[first].u >= 0) ++first;
  ASSERT_LE(first + 6, list.overlay.size());
  for (std::size_t k = first; k < first + 6; ++k) bar_left = std::min(bar_left, list.overlay[k].x);
  EXPECT_LT(text_right, bar_left);
  // The title wraps onto a second line (then is cut): title x2, time, factors = 4 lines
  // of 360/32 ~ 11 px each, plus padding, well under the six a runaway wrap would take.
  EXPECT_GT(text_bottom, 4 * 11.0f);
  EXPECT_LT(text_bottom, 6 * 11.0f + 20);
  EXPECT_GT(text_right, 0.3f * 640);  // the title still uses the free width
}

TEST(Camera, PresetsLookAtTheBridgeAndUnknownNamesAreRejected) {
  SceneExtent e;
  e.min = Eigen::Vector3d(0, -5, 0);
  e.max = Eigen::Vector3d(40, 5, 12);
  e.deck_x_end = 40;
  e.deck_z = 3.6;
  e.deck_width = 10;
  for (const auto& name : known_cameras()) {
    const Camera c = make_camera(name, e, 16.0 / 9.0, std::nullopt);
    // The box centre projects inside the view for every preset.
    const Eigen::Vector4d centre(20, 0, 4, 1);
    const Eigen::Vector4d clip = c.projection(16.0 / 9.0) * c.view() * centre;
    EXPECT_GT(clip.w(), 0) << name;
    EXPECT_LT(std::abs(clip.x() / clip.w()), 1.0) << name;
    EXPECT_LT(std::abs(clip.y() / clip.w()), 1.0) << name;
  }
  try {
    make_camera("three-quater", e, 1.0, std::nullopt);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("did you mean 'three-quarter'"), std::string::npos)
        << err.what();
  }
}

}  // namespace
}  // namespace vbi::render

namespace vbi::render {
namespace {

// Key frames blend with a smoothstep: at the middle of a segment w = 0.5 (the mean of
// the two keys), at a quarter w = 3u^2 - 2u^3 = 0.15625 (u = 1/4); before
// the first and after the last key the camera holds.
TEST(Camera, PathBlendsKeysWithASmoothstepAndHoldsAtTheEnds) {
  SceneExtent e;
  e.min = Eigen::Vector3d(0, -5, 0);
  e.max = Eigen::Vector3d(40, 5, 12);
  e.deck_x_end = 40;
  CameraKey a, b;
  a.time_s = 1;
  a.eye = Eigen::Vector3d(0, -50, 10);
  a.target = Eigen::Vector3d(0, 0, 0);
  a.fov_y_deg = 20;
  b.time_s = 3;
  b.eye = Eigen::Vector3d(40, -50, 30);
  b.target = Eigen::Vector3d(40, 0, 0);
  b.fov_y_deg = 40;
  const std::vector<CameraKey> path{a, b};
  const Camera mid = camera_on_path(path, 2.0, e, 16.0 / 9.0, std::nullopt);
  EXPECT_NEAR(mid.eye.x(), 20.0, 1e-9);
  EXPECT_NEAR(mid.eye.z(), 20.0, 1e-9);
  EXPECT_NEAR(mid.fov_y_deg, 30.0, 1e-9);
  const Camera quarter = camera_on_path(path, 1.5, e, 16.0 / 9.0, std::nullopt);
  EXPECT_NEAR(quarter.eye.x(), 40.0 * 0.15625, 1e-9);
  EXPECT_NEAR(camera_on_path(path, 0.0, e, 1.0, std::nullopt).eye.x(), 0.0, 1e-12);
  EXPECT_NEAR(camera_on_path(path, 9.0, e, 1.0, std::nullopt).target.x(), 40.0, 1e-12);
  // A preset key follows the vehicle: two instants, two different eyes.
  CameraKey t;
  t.preset = "tracking";
  const std::vector<CameraKey> follow{t};
  const Camera c1 = camera_on_path(follow, 0, e, 1.0, Eigen::Vector3d(10, 0, 3));
  const Camera c2 = camera_on_path(follow, 0, e, 1.0, Eigen::Vector3d(20, 0, 3));
  EXPECT_NEAR(c2.eye.x() - c1.eye.x(), 10.0, 1e-9);
}

}  // namespace
}  // namespace vbi::render
