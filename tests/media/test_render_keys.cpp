// The render scene keys of issue 15 as read by simulation::load_study: camera paths,
// slow motion and time maps, with located errors for bad values.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vbi/core/error.h"
#include "vbi/simulation/scene_input.h"

namespace vbi::simulation {
namespace {

namespace fs = std::filesystem;

fs::path scene_with(const std::string& name, const std::string& render) {
  const fs::path dir = fs::path(VBI_TEST_BINARY_DIR) / "test-media-scratch" / "keys";
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".toml");
  std::ofstream(p) << "extends = \"" << VBI_TEST_SOURCE_DIR
                   << "/scenes/verification/moving-force.toml\"\n"
                   << render;
  return p;
}

std::string error_of(const fs::path& p) {
  try {
    load_study(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RenderKeys, CameraPathTimeMapAndSlowMotionAreRead) {
  const auto p = scene_with("good", R"([render]
inset = false
slow_motion = 0.5
fast_forward = 3.0
slow_window_s = 1.5
[[render.camera_path]]
t_s = 0.0
preset = "three-quarter"
[[render.camera_path]]
t_s = 2.0
eye_m = [10.0, -30.0, 8.0]
target_m = [10.0, 0.0, 0.0]
fov_deg = 25.0
[[render.time_map]]
sim_s = 0.0
video_s = 0.0
[[render.time_map]]
sim_s = 2.0
video_s = 8.0
)");
  const auto s = load_study(p);
  const auto& r = s.cases.front().render;
  EXPECT_FALSE(r.inset);
  EXPECT_TRUE(r.strip);
  EXPECT_DOUBLE_EQ(r.slow_motion, 0.5);
  EXPECT_DOUBLE_EQ(r.fast_forward, 3.0);
  EXPECT_DOUBLE_EQ(r.slow_window_s, 1.5);
  ASSERT_EQ(r.camera_path.size(), 2u);
  EXPECT_EQ(r.camera_path[0].preset, "three-quarter");
  ASSERT_TRUE(r.camera_path[1].eye.has_value());
  EXPECT_DOUBLE_EQ(r.camera_path[1].eye->y(), -30.0);
  EXPECT_DOUBLE_EQ(r.camera_path[1].fov_deg, 25.0);
  ASSERT_EQ(r.time_map.size(), 2u);
  EXPECT_DOUBLE_EQ(r.time_map[1].second, 8.0);
}

TEST(RenderKeys, BadKeysAreLocatedErrors) {
  // Key frames out of order: the second key's t_s, with its line.
  auto e = error_of(scene_with("order", R"([render]
[[render.camera_path]]
t_s = 1.0
preset = "tracking"
[[render.camera_path]]
t_s = 0.5
preset = "tracking"
)"));
  EXPECT_NE(e.find(":7:"), std::string::npos) << e;
  EXPECT_NE(e.find("render.camera_path[1].t_s"), std::string::npos) << e;
  // An unknown preset names the known ones.
  e = error_of(scene_with("preset", "[[render.camera_path]]\nt_s = 0.0\npreset = \"wide\"\n"));
  EXPECT_NE(e.find("tracking"), std::string::npos) << e;
  // Neither preset nor eye/target.
  e = error_of(scene_with("empty", "[[render.camera_path]]\nt_s = 0.0\n"));
  EXPECT_NE(e.find("eye_m"), std::string::npos) << e;
  // A time map that goes back in video time.
  e = error_of(scene_with("map", R"([[render.time_map]]
sim_s = 0.0
video_s = 1.0
[[render.time_map]]
sim_s = 1.0
video_s = 0.5
)"));
  EXPECT_NE(e.find("render.time_map[1]"), std::string::npos) << e;
  e = error_of(scene_with("slow", "[render]\nslow_motion = 0.0\n"));
  EXPECT_NE(e.find("render.slow_motion"), std::string::npos) << e;
}

}  // namespace
}  // namespace vbi::simulation
