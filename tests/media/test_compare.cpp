// vbi compare on two results folders rendered from the test arch: identical folders
// pass, a deliberate change (the amplification doubled) fails with diff images and a
// report, and folders that do not pair are bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "scenes.h"
#include "vbi/core/error.h"
#include "vbi/media/compare.h"
#include "vbi/render/animation.h"
#include "vbi/render/png.h"
#include "vbi/render/renderer.h"

namespace vbi::media {
namespace {

namespace fs = std::filesystem;

/// A results folder with three frames and one still of the test arch.
fs::path make_results(const std::string& name, double amplification) {
  const fs::path dir = fs::path(VBI_TEST_BINARY_DIR) / "test-media-scratch" / name;
  fs::remove_all(dir);
  const auto scene = render::testing::make_arch_scene();
  const auto car = render::testing::make_box_vehicle();
  render::RenderSettings s;
  s.width = 160;
  s.height = 90;
  s.deck_colour_range_m = 0.03;
  render::Renderer r(scene.model, scene.deck, s, amplification);
  for (int k = 0; k < 3; ++k)
    render::write_png(render::frame_path(dir, "case", k),
                      r.render(render::testing::make_frame(scene, car, 10 + 5 * k, -2, 1, 0.02,
                                                           0.01, car.dofs(-0.01, 0, 0))));
  render::write_png(dir / "stills" / "case-three-quarter.png",
                    r.render(render::testing::make_frame(scene, car, 20, -2, 1, 0.02, 0.01,
                                                         car.dofs(-0.01, 0, 0))));
  return dir;
}

fs::path out_dir(const std::string& name) {
  const fs::path d = fs::path(VBI_TEST_BINARY_DIR) / "test-media-scratch" / ("cmp-" + name);
  fs::remove_all(d);
  return d;
}

TEST(Compare, IdenticalRendersPass) {
  const auto a = make_results("same-a", 50), b = make_results("same-b", 50);
  const auto out = out_dir("same");
  const auto r = compare_results(a, b, out, {});
  ASSERT_EQ(r.images.size(), 4u);
  EXPECT_EQ(r.failures, 0);
  for (const auto& c : r.images) EXPECT_EQ(c.largest_channel_difference, 0) << c.path;
  EXPECT_TRUE(fs::exists(out / "compare.json"));
  EXPECT_TRUE(fs::exists(out / "compare.html"));
  EXPECT_FALSE(fs::exists(out / "diff"));
}

TEST(Compare, ADoubledAmplificationFailsWithDiffImagesAndAReport) {
  const auto a = make_results("amp-50", 50), b = make_results("amp-100", 100);
  const auto out = out_dir("amp");
  const auto r = compare_results(a, b, out, {});
  ASSERT_EQ(r.images.size(), 4u);
  EXPECT_EQ(r.failures, 4);  // the deck moves twice as far, and the overlay says x 100
  for (const auto& c : r.images) {
    EXPECT_FALSE(c.passed) << c.path;
    EXPECT_GT(c.failing_share, 0.005) << c.path;
    EXPECT_TRUE(fs::exists(out / c.diff)) << c.diff;
  }
  std::ifstream in(out / "compare.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["failures"], 4);
  EXPECT_EQ(j["passed"], false);
  EXPECT_EQ(j["tolerance"]["channel"], 24);
  // A tolerance wide enough for the change passes the same pair.
  EXPECT_EQ(compare_results(a, b, out_dir("amp-loose"), {255, 1.0}).failures, 0);
}

TEST(Compare, AMissingFrameIsBadInput) {
  const auto a = make_results("miss-a", 50), b = make_results("miss-b", 50);
  fs::remove(b / "frames" / "case" / "frame_00002.png");
  try {
    compare_results(a, b, out_dir("miss"), {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames/case/frame_00002.png"), std::string::npos)
        << e.what();
  }
  // The other way round: an extra image in NEW is as much a mismatch.
  EXPECT_THROW(compare_results(b, a, out_dir("miss2"), {}), InputError);
  EXPECT_THROW(compare_results(a, a / "nonexistent", out_dir("miss3"), {}), InputError);
}

}  // namespace
}  // namespace vbi::media
