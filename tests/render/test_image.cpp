#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vbi/core/error.h"
#include "vbi/render/image.h"
#include "vbi/render/png.h"

namespace vbi::render {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  auto dir = fs::path(VBI_TEST_BINARY_DIR) / "test-render-scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Image pattern(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 7 + y);
      p[1] = static_cast<std::uint8_t>(y * 13);
      p[2] = static_cast<std::uint8_t>((x ^ y) * 5);
      p[3] = static_cast<std::uint8_t>(255 - x);
    }
  return img;
}

TEST(Png, RoundTripIsLossless) {
  // PNG is lossless: what is read back must be bit-identical, alpha included.
  const auto dir = scratch("png");
  const Image img = pattern(37, 23);
  write_png(dir / "a.png", img);
  const Image back = read_png(dir / "a.png");
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 23);
  EXPECT_EQ(back.rgba, img.rgba);
  // Atomic writing leaves no temporary behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(Png, OpaqueImagesAreStoredAsRgbAndReadBackTheSame) {
  // Every alpha 255: the file holds RGB (colour type 2 in the IHDR chunk, byte 25) and is
  // read back as the same RGBA bytes.
  const auto dir = scratch("png-rgb");
  Image img = pattern(41, 19);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  write_png(dir / "opaque.png", img);
  EXPECT_EQ(read_png(dir / "opaque.png").rgba, img.rgba);
  std::ifstream in(dir / "opaque.png", std::ios::binary);
  std::vector<char> head(26);
  in.read(head.data(), 26);
  EXPECT_EQ(head[25], 2);
  // One translucent pixel keeps the alpha channel (colour type 6).
  img.rgba[3] = 254;
  write_png(dir / "translucent.png", img);
  EXPECT_EQ(read_png(dir / "translucent.png").rgba, img.rgba);
  std::ifstream in2(dir / "translucent.png", std::ios::binary);
  in2.read(head.data(), 26);
  EXPECT_EQ(head[25], 6);
}

TEST(Png, WritesIntoNewFolders) {
  const auto dir = scratch("png-folders");
  write_png(dir / "x" / "y" / "b.png", pattern(4, 4));
  EXPECT_TRUE(fs::exists(dir / "x" / "y" / "b.png"));
}

TEST(Png, ReadingANonPngNamesTheFile) {
  const auto dir = scratch("png-bad");
  { std::ofstream(dir / "bad.png") << "not a png"; }
  try {
    read_png(dir / "bad.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos);
  }
  EXPECT_THROW(read_png(dir / "missing.png"), InputError);
}

TEST(Image, SideBySideKeepsBothAndPadsTheShorter) {
  const Image a(3, 2, 10, 20, 30), b(4, 5, 200, 100, 50);
  const Image s = side_by_side(a, b);
  ASSERT_EQ(s.width, 7);
  ASSERT_EQ(s.height, 5);
  EXPECT_EQ(s.pixel(2, 1)[0], 10);
  EXPECT_EQ(s.pixel(3, 4)[0], 200);
  EXPECT_EQ(s.pixel(0, 3)[0], 0);  // padding below the shorter image
  EXPECT_EQ(s.pixel(0, 3)[3], 255);
}

TEST(Image, CompareCountsPixelsBeyondTheThreshold) {
  Image a(10, 10, 100, 100, 100), b = a;
  b.pixel(1, 1)[0] = 110;  // within a threshold of 16
  b.pixel(2, 2)[1] = 140;  // beyond
  b.pixel(3, 3)[2] = 0;    // beyond, largest
  const auto d = compare_images(a, b, 16);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.largest_channel_difference, 100);
  EXPECT_EQ(d.differing_pixels, 2);
  EXPECT_DOUBLE_EQ(d.differing_share, 0.02);
  const Image diff = difference_image(a, b, 16);
  EXPECT_GT(diff.pixel(2, 2)[0], 128);
  EXPECT_EQ(diff.pixel(2, 2)[1], 0);
  EXPECT_EQ(diff.pixel(1, 1)[0], diff.pixel(1, 1)[1]);  // grey context
  EXPECT_FALSE(compare_images(a, Image(9, 10), 16).same_size);
}

}  // namespace
}  // namespace vbi::render
