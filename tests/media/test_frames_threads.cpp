// Frames do not depend on the number of threads that draw them (issue 15): the same
// small case rendered by media::render_outputs with one TBB worker and with two gives
// byte-identical PNG files, frame by frame, and the same stills and poster.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "vbi/media/render_outputs.h"
#include "vbi/simulation/scene_input.h"
#include "vbi/simulation/study.h"

namespace vbi::media {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The sprung mass crossing the 25 m beam, drawn at 160 x 90 with every annotation.
fs::path scene() {
  const fs::path dir = fs::path(VBI_TEST_BINARY_DIR) / "test-media-scratch" / "threads";
  fs::create_directories(dir);
  const fs::path p = dir / "scene.toml";
  std::ofstream(p) << "extends = \"" << VBI_TEST_SOURCE_DIR
                   << "/scenes/verification/yang-yau-sprung-mass.toml\"\n"
                   << R"([render]
enabled = true
width_px = 160
height_px = 90
fps = 20.0
slow_motion = 0.5
slow_window_s = 0.3
stills = ["three-quarter", "tracking"]
)";
  return p;
}

fs::path render_with(int threads, const std::string& name) {
  const fs::path out = fs::path(VBI_TEST_BINARY_DIR) / "test-media-scratch" / "threads" / name;
  fs::remove_all(out);
  fs::create_directories(out);
  const auto study = simulation::load_study(scene());
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(threads));
  simulation::StudyOptions options;
  options.jobs = threads;
  const auto result = simulation::run_study(study, out, options);
  render_outputs(out, study, result.outcomes);
  return out;
}

TEST(FramesThreads, OneAndTwoThreadsWriteTheSameBytes) {
  const fs::path one = render_with(1, "one"), two = render_with(2, "two");
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(one)) {
    const auto ext = entry.path().extension();
    if (!entry.is_regular_file() || ext != ".png") continue;
    const fs::path rel = fs::relative(entry.path(), one);
    ASSERT_TRUE(fs::exists(two / rel)) << rel;
    EXPECT_TRUE(bytes_of(entry.path()) == bytes_of(two / rel)) << rel << " differs";
    ++compared;
  }
  // At least a few frames, two stills and the poster.
  EXPECT_GE(compared, 10);
  EXPECT_TRUE(fs::exists(one / "frames"));
}

}  // namespace
}  // namespace vbi::media
