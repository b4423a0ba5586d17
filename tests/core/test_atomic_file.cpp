#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "vbi/core/atomic_file.h"

namespace vbi {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("vbi-test-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, CommittedFileAppearsWithContentAndNoTemporaryRemains) {
  auto dir = fresh_dir("atomic-commit");
  write_file_atomic(dir / "sub" / "a.txt", "hello");
  EXPECT_EQ(slurp(dir / "sub" / "a.txt"), "hello");
  int entries = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir / "sub")) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, AbandonedWriteLeavesThePreviousFileUntouched) {
  auto dir = fresh_dir("atomic-abandon");
  write_file_atomic(dir / "a.txt", "old");
  {
    AtomicFile f(dir / "a.txt");
    f.stream() << "half of a new fi";
    // destroyed without commit(): as if the run were interrupted
  }
  EXPECT_EQ(slurp(dir / "a.txt"), "old");
  int entries = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, TemporaryNameKeepsExtensionAndFolder) {
  auto t = temp_name_for(fs::path("/x/y/movie.mp4"));
  EXPECT_EQ(t.parent_path(), fs::path("/x/y"));
  EXPECT_EQ(t.extension(), ".mp4");
  EXPECT_NE(t.filename(), fs::path("movie.mp4"));
}

/// Bytes that differ from position to position (so a block written twice or dropped shows).
std::string pattern(std::size_t n, unsigned seed) {
  std::string s(n, '\0');
  std::uint32_t x = seed * 2654435761u + 1u;
  for (auto& c : s) {
    x = x * 1664525u + 1013904223u;
    c = static_cast<char>(x >> 24);
  }
  return s;
}

std::string slurp_binary(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Lengths around the 4096-byte blocks and the 4 MB staging buffer, in pieces of odd sizes:
// the file holds exactly what was written, whether the folder takes O_DIRECT (the test
// folder on disk) or not (/dev/shm, tmpfs, where it falls back to buffered writes).
TEST(UncachedAtomicFile, HoldsExactlyTheBytesWrittenAtAnyLength) {
  std::vector<fs::path> dirs{fresh_dir("uncached")};
  if (fs::is_directory("/dev/shm")) {
    dirs.push_back(fs::path("/dev/shm") / "vbi-test-uncached");
    fs::remove_all(dirs.back());
    fs::create_directories(dirs.back());
  }
  const std::size_t mb4 = std::size_t{4} << 20;
  for (const auto& dir : dirs)
    for (const std::size_t n :
         {std::size_t{0}, std::size_t{1}, std::size_t{4095}, std::size_t{4096}, std::size_t{4097},
          mb4 - 1, mb4, mb4 + 3, 3 * mb4 + 12345}) {
      const std::string content = pattern(n, static_cast<unsigned>(n));
      const fs::path file = dir / fmt::format("f{}.bin", n);
      {
        UncachedAtomicFile f(file);
        std::size_t at = 0, piece = 1;
        while (at < n) {
          const std::size_t take = std::min(piece, n - at);
          f.write(content.data() + at, take);
          at += take;
          piece = piece * 7 + 3;  // 1, 10, 73, ... up to whole megabytes
        }
        f.commit();
      }
      EXPECT_EQ(fs::file_size(file), n) << dir << " " << n;
      EXPECT_TRUE(slurp_binary(file) == content) << dir << " " << n;
    }
  for (const auto& dir : dirs) {
    int temporaries = 0;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().front() == '.') ++temporaries;
    EXPECT_EQ(temporaries, 0) << dir;
  }
  if (dirs.size() > 1) fs::remove_all(dirs.back());
}

TEST(UncachedAtomicFile, AnAbandonedWriteLeavesThePreviousFileAndNoTemporary) {
  auto dir = fresh_dir("uncached-abandon");
  write_file_atomic(dir / "a.bin", "old");
  {
    UncachedAtomicFile f(dir / "a.bin");
    const std::string half = pattern(5'000'000, 3);
    f.write(half.data(), half.size());  // more than the staging buffer: some of it is on disk
  }
  EXPECT_EQ(slurp(dir / "a.bin"), "old");
  int entries = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

}  // namespace
}  // namespace vbi
