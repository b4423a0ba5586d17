// The mode cache: a hit gives back exactly what the solver gave, a damaged entry is
// detected and recomputed, any change to the model or the request is a miss, and two
// solves storing one entry at once leave a valid entry. Every test uses its own
// temporary folder, never the user's cache.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "fem_test_models.h"
#include "vbi/fem/assembly.h"
#include "vbi/fem/modal.h"
#include "vbi/fem/mode_cache.h"

namespace vbi::fem {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("vbi-mode-cache-test-" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// A cantilever in 3D, `elements` beams of the test section, stiffnesses scaled.
Model cantilever(int elements, double stiffness_scale = 1.0) {
  Section s = testing::test_section();
  s.EA *= stiffness_scale;
  s.EIy *= stiffness_scale;
  s.EIz *= stiffness_scale;
  s.GJ *= stiffness_scale;
  Model m = testing::straight_beam(4.0, elements, s);
  m.supports.push_back({0, kAllDofs});
  return m;
}

std::vector<fs::path> entries(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".modes") out.push_back(e.path());
  return out;
}

ModalRequest lowest(int count) {
  ModalRequest r;
  r.count = count;
  return r;
}

void expect_identical(const ModalResult& a, const ModalResult& b) {
  ASSERT_EQ(a.omega.size(), b.omega.size());
  for (Eigen::Index k = 0; k < a.omega.size(); ++k) EXPECT_EQ(a.omega[k], b.omega[k]) << k;
  EXPECT_TRUE(a.shapes == b.shapes);
  EXPECT_TRUE(a.shapes_full == b.shapes_full);
  EXPECT_TRUE(a.effective_mass == b.effective_mass);
  EXPECT_EQ(a.dominant_direction, b.dominant_direction);
}

TEST(ModeCache, HitGivesBackTheSolverResultBitForBit) {
  TempDir tmp;
  const ModeCache cache(tmp.path() / "vbi");
  const Model m = cantilever(30);
  const AssembledModel sys = assemble(m);
  const ModalResult fresh = modal_analysis(m, sys, lowest(12));
  const ModalResult stored = modal_analysis(m, sys, lowest(12), &cache);
  ASSERT_EQ(entries(cache.dir()).size(), 1u);
  const ModalResult read = modal_analysis(m, sys, lowest(12), &cache);
  expect_identical(fresh, stored);
  expect_identical(fresh, read);
}

TEST(ModeCache, AnEntryIsReallyRead) {
  // Overwrite the entry with different (valid) eigenvalues: the next analysis must
  // return them, so a hit skips the solver.
  TempDir tmp;
  const ModeCache cache(tmp.path());
  const Model m = cantilever(20);
  const AssembledModel sys = assemble(m);
  const ModalResult first = modal_analysis(m, sys, lowest(6), &cache);
  const auto files = entries(tmp.path());
  ASSERT_EQ(files.size(), 1u);
  const std::string key = files[0].stem().string();
  auto pairs = cache.load(key);
  ASSERT_TRUE(pairs.has_value());
  pairs->values *= 4.0;  // omega doubles
  cache.store(key, *pairs);
  const ModalResult second = modal_analysis(m, sys, lowest(6), &cache);
  for (Eigen::Index k = 0; k < first.omega.size(); ++k)
    EXPECT_DOUBLE_EQ(second.omega[k], 2.0 * first.omega[k]);
}

TEST(ModeCache, CorruptOrTruncatedEntriesAreRecomputed) {
  TempDir tmp;
  const ModeCache cache(tmp.path());
  const Model m = cantilever(20);
  const AssembledModel sys = assemble(m);
  const ModalResult fresh = modal_analysis(m, sys, lowest(6), &cache);
  const fs::path file = entries(tmp.path()).at(0);
  const auto size = fs::file_size(file);
  {
    // One flipped bit inside the mode shapes.
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(size / 2));
    char c = 0;
    f.read(&c, 1);
    c = static_cast<char>(c ^ 0x10);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.write(&c, 1);
  }
  EXPECT_FALSE(cache.load(file.stem().string()).has_value());
  expect_identical(fresh, modal_analysis(m, sys, lowest(6), &cache));
  // The recomputed entry replaced the damaged one.
  EXPECT_TRUE(cache.load(file.stem().string()).has_value());
  fs::resize_file(file, size - 100);
  EXPECT_FALSE(cache.load(file.stem().string()).has_value());
  expect_identical(fresh, modal_analysis(m, sys, lowest(6), &cache));
  fs::resize_file(file, 10);
  EXPECT_FALSE(cache.load(file.stem().string()).has_value());
  expect_identical(fresh, modal_analysis(m, sys, lowest(6), &cache));
}

TEST(ModeCache, AnyChangeToModelOrRequestIsAMiss) {
  TempDir tmp;
  const ModeCache cache(tmp.path());
  const Model base = cantilever(20);
  const AssembledModel sys = assemble(base);
  modal_analysis(base, sys, lowest(6), &cache);
  std::size_t expected = 1;
  auto expect_new_entry = [&](const Model& m, const ModalRequest& r, const char* what) {
    const AssembledModel s = assemble(m);
    const ModalResult cached = modal_analysis(m, s, r, &cache);
    EXPECT_EQ(entries(tmp.path()).size(), ++expected) << what;
    expect_identical(modal_analysis(m, s, r), cached);
  };
  // Section: stiffness (K changes) and density (only M changes).
  expect_new_entry(cantilever(20, 1.05), lowest(6), "section stiffness");
  Model denser = cantilever(20);
  denser.sections[0].mass_per_length *= 1.01;
  expect_new_entry(denser, lowest(6), "section density");
  // Mesh: one more element.
  expect_new_entry(cantilever(21), lowest(6), "mesh");
  // Support (the same size of K, another pattern of values).
  Model pinned = cantilever(20);
  pinned.supports.push_back({20, 1u << kUz});
  expect_new_entry(pinned, lowest(6), "support");
  // Analysis: another count, and a frequency limit.
  expect_new_entry(base, lowest(7), "mode count");
  ModalRequest below;
  below.count = 40;
  below.max_frequency_hz = 200.0;
  expect_new_entry(base, below, "frequency limit");
  below.max_frequency_hz = 201.0;
  expect_new_entry(base, below, "another frequency limit");
  // And the unchanged model is still a hit.
  modal_analysis(base, sys, lowest(6), &cache);
  EXPECT_EQ(entries(tmp.path()).size(), expected);
}

TEST(ModeCache, KeyCoversPatternAndValues) {
  Eigen::SparseMatrix<double> A(3, 3), B(3, 3);
  A.insert(0, 0) = 1.0;
  A.insert(1, 1) = 2.0;
  A.insert(2, 2) = 3.0;
  B = A;
  const std::string k0 = ModeCache::key(A, B, "r");
  EXPECT_EQ(k0.size(), 32u);
  EXPECT_EQ(k0, ModeCache::key(A, B, "r"));
  EXPECT_NE(k0, ModeCache::key(A, B, "s"));
  Eigen::SparseMatrix<double> C = A;
  C.coeffRef(2, 2) = std::nextafter(3.0, 4.0);  // one ulp
  EXPECT_NE(k0, ModeCache::key(C, B, "r"));
  EXPECT_NE(k0, ModeCache::key(A, C, "r"));
  Eigen::SparseMatrix<double> D = A;
  D.insert(1, 0) = 0.0;  // same values, another pattern
  D.makeCompressed();
  EXPECT_NE(k0, ModeCache::key(D, B, "r"));
}

TEST(ModeCache, TwoSolvesStoringAtOnceLeaveOneValidEntry) {
  TempDir tmp;
  const Model m = cantilever(40);
  const AssembledModel sys = assemble(m);
  const ModalResult fresh = modal_analysis(m, sys, lowest(10));
  ModalResult a, b;
  {
    const ModeCache ca(tmp.path()), cb(tmp.path());
    std::thread ta([&] { a = modal_analysis(m, sys, lowest(10), &ca); });
    std::thread tb([&] { b = modal_analysis(m, sys, lowest(10), &cb); });
    ta.join();
    tb.join();
  }
  expect_identical(fresh, a);
  expect_identical(fresh, b);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(tmp.path())) {
    ++files;
    EXPECT_EQ(e.path().extension(), ".modes") << "a temporary survived: " << e.path();
  }
  EXPECT_EQ(files, 1u);
  const ModeCache c(tmp.path());
  expect_identical(fresh, modal_analysis(m, sys, lowest(10), &c));
}

TEST(ModeCache, DefaultFolderFollowsXdg) {
  const char* old = std::getenv("XDG_CACHE_HOME");
  const std::string saved = old ? old : "";
  ::setenv("XDG_CACHE_HOME", "/some/where", 1);
  EXPECT_EQ(ModeCache::default_dir(), fs::path("/some/where/vbi"));
  ::setenv("XDG_CACHE_HOME", "relative/is/ignored", 1);
  if (const char* home = std::getenv("HOME")) {
    EXPECT_EQ(ModeCache::default_dir(), fs::path(home) / ".cache" / "vbi");
  }
  if (old)
    ::setenv("XDG_CACHE_HOME", saved.c_str(), 1);
  else
    ::unsetenv("XDG_CACHE_HOME");
}

}  // namespace
}  // namespace vbi::fem
