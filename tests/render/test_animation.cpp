#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "vbi/core/error.h"
#include "vbi/render/animation.h"
#include "vbi/render/png.h"

namespace vbi::render {
namespace {

namespace fs = std::filesystem;

fs::path make_frames(const std::string& name, int count, int w, int h) {
  const auto dir = fs::path(VBI_TEST_BINARY_DIR) / "test-render-scratch" / name;
  fs::remove_all(dir);
  for (int k = 0; k < count; ++k) {
    Image img(w, h, static_cast<std::uint8_t>(40 * k), 90, 160);
    write_png(frame_path(dir, "case-a", k + 3), img);
  }
  return dir;
}

/// Sets PATH for the scope of a test.
struct PathGuard {
  std::string saved;
  explicit PathGuard(const char* value) : saved(std::getenv("PATH") ? std::getenv("PATH") : "") {
    setenv("PATH", value, 1);
  }
  ~PathGuard() { setenv("PATH", saved.c_str(), 1); }
};

TEST(Animation, FramePathIsDirFramesCaseFrameNumber) {
  EXPECT_EQ(frame_path("out", "arch-a", 7), fs::path("out/frames/arch-a/frame_00007.png"));
  EXPECT_EQ(frame_path("/r", "c", 12345), fs::path("/r/frames/c/frame_12345.png"));
}

TEST(Animation, WithoutFfmpegANoticeAndTheFramesStay) {
  const auto dir = make_frames("no-ffmpeg", 3, 20, 10);
  const auto frames = dir / "frames" / "case-a";
  PathGuard path("/nonexistent-vbi-test");
  const auto r = assemble_animation(frames, 25, dir / "a.mp4", dir / "a.gif");
  EXPECT_FALSE(r.made);
  EXPECT_NE(r.notice.find("ffmpeg not found"), std::string::npos) << r.notice;
  EXPECT_EQ(r.notice.find('\n'), std::string::npos);  // one line
  EXPECT_TRUE(fs::exists(frames / "frame_00003.png"));
  EXPECT_FALSE(fs::exists(dir / "a.mp4"));
}

TEST(Animation, BadArgumentsAreInputErrors) {
  const auto dir = make_frames("bad-args", 1, 8, 8);
  EXPECT_THROW(assemble_animation(dir, 0, dir / "a.mp4", ""), InputError);
  EXPECT_THROW(assemble_animation(dir, 25, dir / "a.mp4", dir / "a.png"), InputError);
}

TEST(Animation, FfmpegMakesMp4AndPreviewFromOddSizedFrames) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg not installed";
  const auto dir = make_frames("ffmpeg", 6, 33, 21);  // odd size: must be made even for yuv420p
  const auto frames = dir / "frames" / "case-a";
  const auto r = assemble_animation(frames, 10, dir / "out" / "a.mp4", dir / "out" / "a.webp");
  ASSERT_TRUE(r.made) << r.notice;
  EXPECT_GT(fs::file_size(dir / "out" / "a.mp4"), 100u);
  EXPECT_GT(fs::file_size(dir / "out" / "a.webp"), 20u);
  const auto g = assemble_animation(frames, 10, dir / "out" / "b.mp4", dir / "out" / "b.gif");
  ASSERT_TRUE(g.made) << g.notice;
  int leftovers = 0;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    if (e.path().filename().string().front() == '.') ++leftovers;
  EXPECT_EQ(leftovers, 0);  // no temporaries or logs left behind
}

// Issue 17: an empty PATH entry means the current folder; a program planted there must
// never be run.
TEST(Animation, FindOnPathSkipsEmptyAndRelativeEntries) {
  const auto dir = fs::path(VBI_TEST_BINARY_DIR) / "test-render-scratch" / "cwd-ffmpeg";
  fs::create_directories(dir);
  const auto fake = dir / "vbi-fake-tool";
  { std::ofstream(fake) << "#!/bin/sh\nexit 0\n"; }
  fs::permissions(fake, fs::perms::owner_all);
  const auto saved = fs::current_path();
  fs::current_path(dir);
  {
    PathGuard path(":/nonexistent-vbi-test:.:relative");
    EXPECT_TRUE(find_on_path("vbi-fake-tool").empty());
  }
  {
    const std::string absolute = "/nonexistent-vbi-test:" + dir.string();
    PathGuard path(absolute.c_str());
    EXPECT_EQ(find_on_path("vbi-fake-tool"), fake);
  }
  fs::current_path(saved);
}

TEST(Animation, FfmpegPathsHaveTheFilePrefixAndLiteralPercentDoubled) {
  EXPECT_EQ(ffmpeg_path_argument("/r/100%/frames/c/frame_%05d.png", true),
            "file:/r/100%%/frames/c/frame_%05d.png");
  EXPECT_EQ(ffmpeg_path_argument("/r/a%d.mp4", false), "file:/r/a%d.mp4");
  // Relative names become absolute, so "pipe:1" or "-y" cannot be read as anything else.
  const std::string rel = ffmpeg_path_argument("pipe:1", false);
  EXPECT_EQ(rel.rfind("file:/", 0), 0u) << rel;
}

TEST(Animation, FfmpegAssemblesFramesUnderAFolderWithPercentAndColon) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg not installed";
  const auto dir = make_frames("odd%d name:x", 4, 16, 16);
  const auto frames = dir / "frames" / "case-a";
  const auto r = assemble_animation(frames, 10, dir / "out%s" / "a.mp4", {});
  ASSERT_TRUE(r.made) << r.notice;
  EXPECT_GT(fs::file_size(dir / "out%s" / "a.mp4"), 100u);
}

// The streaming encoder: frames handed over in memory make the same outputs as files would,
// and a failure or a missing ffmpeg leaves nothing behind.
TEST(AnimationEncoder, FramesFromMemoryMakeMp4AndPreview) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg not installed";
  const auto dir = fs::path(VBI_TEST_BINARY_DIR) / "test-render-scratch" / "encoder";
  fs::remove_all(dir);
  {
    AnimationEncoder e(10, 33, 21, dir / "a.mp4", dir / "a.webp");  // odd size, as above
    ASSERT_TRUE(e.active());
    for (int k = 0; k < 6; ++k) e.add(Image(33, 21, static_cast<std::uint8_t>(40 * k), 90, 160));
    EXPECT_THROW(e.add(Image(32, 21)), Error);  // another size is refused
    const auto r = e.finish();
    ASSERT_TRUE(r.made) << r.notice;
  }
  EXPECT_GT(fs::file_size(dir / "a.mp4"), 100u);
  EXPECT_GT(fs::file_size(dir / "a.webp"), 20u);
  int leftovers = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().front() == '.') ++leftovers;
  EXPECT_EQ(leftovers, 0);  // no temporaries or logs
  // No frames: ffmpeg has nothing to encode, and nothing is written.
  AnimationEncoder none(10, 16, 16, dir / "b.mp4", {});
  EXPECT_FALSE(none.finish().made);
  EXPECT_FALSE(fs::exists(dir / "b.mp4"));
}

/// The frames of an animated WebP (RIFF "ANMF" chunks): their durations in ms.
std::vector<int> webp_frame_durations(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<int> out;
  auto le = [&](std::size_t at, int bytes) {
    unsigned v = 0;
    for (int b = bytes - 1; b >= 0; --b) v = (v << 8) | static_cast<unsigned char>(d[at + b]);
    return v;
  };
  if (d.size() < 12 || d.compare(0, 4, "RIFF") != 0 || d.compare(8, 4, "WEBP") != 0) return out;
  for (std::size_t i = 12; i + 8 <= d.size();) {
    const unsigned size = le(i + 4, 4);
    if (d.compare(i, 4, "ANMF") == 0 && i + 8 + 15 <= d.size())
      out.push_back(static_cast<int>(le(i + 8 + 12, 3)));
    i += 8 + size + (size & 1u);
  }
  return out;
}

// At 30 fps the preview is given every third frame at 10 fps (not all of them for ffmpeg to
// drop two in three); at 25 fps, no whole multiple of 10, ffmpeg's fps filter still picks.
// Either way the preview runs at 10 fps over the animation's length.
TEST(AnimationEncoder, ThePreviewRunsAt10FpsOverTheWholeAnimation) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg not installed";
  const auto dir = fs::path(VBI_TEST_BINARY_DIR) / "test-render-scratch" / "encoder-stride";
  fs::remove_all(dir);
  for (const int fps : {30, 25}) {
    const fs::path preview = dir / fmt::format("p{}.webp", fps);
    {
      AnimationEncoder e(fps, 32, 18, dir / fmt::format("p{}.mp4", fps), preview);
      ASSERT_TRUE(e.active());
      // Two seconds of frames, each far from the others in colour: libwebp's lossy
      // animation merges frames that differ by less than a quality-dependent step.
      for (int k = 0; k < 2 * fps; ++k)
        e.add(Image(32, 18, static_cast<std::uint8_t>((97 * k) % 256),
                    static_cast<std::uint8_t>((151 * k) % 256),
                    static_cast<std::uint8_t>((59 * k) % 256)));
      const auto r = e.finish();
      ASSERT_TRUE(r.made) << r.notice;
    }
    const std::vector<int> durations = webp_frame_durations(preview);
    int total = 0;
    for (int ms : durations) total += ms;
    EXPECT_EQ(durations.size(), 20u) << fps << " fps";
    EXPECT_EQ(total, 2000) << fps << " fps";
  }
}

TEST(AnimationEncoder, WithoutFfmpegItIsInactiveWithANotice) {
  const auto dir = fs::path(VBI_TEST_BINARY_DIR) / "test-render-scratch" / "encoder-none";
  fs::remove_all(dir);
  PathGuard path("/nonexistent-vbi-test");
  AnimationEncoder e(25, 16, 16, dir / "a.mp4", dir / "a.webp");
  EXPECT_FALSE(e.active());
  e.add(Image(16, 16));  // does nothing
  const auto r = e.finish();
  EXPECT_FALSE(r.made);
  EXPECT_NE(r.notice.find("ffmpeg not found"), std::string::npos) << r.notice;
  EXPECT_FALSE(fs::exists(dir / "a.mp4"));
  EXPECT_THROW(AnimationEncoder(0, 16, 16, dir / "a.mp4", {}), InputError);
  EXPECT_THROW(AnimationEncoder(25, 16, 16, dir / "a.mp4", dir / "a.png"), InputError);
}

}  // namespace
}  // namespace vbi::render
