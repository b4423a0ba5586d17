// The mode cache: a hit gives back exactly what the solver gave, a damaged entry is
// detected and recomputed, any change to the model or the request is a miss, and two
// solves storing one entry at once leave a valid entry. Every test uses its own
// temporary folder, never the user's cache.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "fem_test_models.h"
#include "temp_dir.h"
#include "vbi/core/error.h"
#include "vbi/fem/assembly.h"
#include "vbi/fem/modal.h"
#include "vbi/fem/mode_cache.h"

namespace vbi::fem {
namespace {

namespace fs = std::filesystem;

using vbi::test::TempDir;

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

/// The entry of `key` opens and every one of its blocks passes its check.
bool readable(const ModeCache& cache, const std::string& key) {
  auto e = cache.open(key);
  if (!e) return false;
  std::vector<int> all(static_cast<std::size_t>(e->full_dofs()));
  for (int i = 0; i < e->full_dofs(); ++i) all[static_cast<std::size_t>(i)] = i;
  Eigen::MatrixXd rows;
  return e->read_rows(all, e->modes(), rows);
}

/// Flips one bit of the byte at `offset`.
void flip_bit(const fs::path& file, std::uintmax_t offset) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ 0x10);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&c, 1);
}

/// A cantilever's lowest `count` modes solved and stored in a fresh cache of its own: the
/// set-up of the tests that then damage, replace or map the one entry.
struct StoredEntry {
  StoredEntry(int elements, int count)
      : cache(tmp.path()),
        model(cantilever(elements)),
        sys(assemble(model)),
        full(modal_analysis(model, sys, lowest(count), &cache)),
        file(entries(tmp.path()).at(0)),
        key(file.stem().string()),
        size(fs::file_size(file)),
        shapes_at(size - sizeof(double) * static_cast<std::size_t>(count) *
                             static_cast<std::size_t>(sys.full_size())) {}
  TempDir tmp;
  const ModeCache cache;
  const Model model;
  const AssembledModel sys;
  const ModalResult full;
  const fs::path file;
  const std::string key;
  const std::uintmax_t size;
  /// The shapes are the file's last full DOFs x count doubles, DOF-major.
  const std::uintmax_t shapes_at;
};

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
  auto entry = cache.open(key);
  ASSERT_TRUE(entry.has_value());
  ModeTable table = entry->table();
  table.values *= 4.0;  // omega doubles
  std::vector<int> all(static_cast<std::size_t>(sys.full_size()));
  for (int i = 0; i < sys.full_size(); ++i) all[static_cast<std::size_t>(i)] = i;
  Eigen::MatrixXd by_dof;
  ASSERT_TRUE(entry->read_rows(all, entry->modes(), by_dof));
  entry.reset();
  cache.store(key, table, by_dof.transpose(), sys.reduced_size());
  const ModalResult second = modal_analysis(m, sys, lowest(6), &cache);
  for (Eigen::Index k = 0; k < first.omega.size(); ++k)
    EXPECT_DOUBLE_EQ(second.omega[k], 2.0 * first.omega[k]);
  EXPECT_TRUE(second.shapes_full == first.shapes_full);
}

TEST(ModeCache, CorruptOrTruncatedEntriesAreRecomputed) {
  TempDir tmp;
  const ModeCache cache(tmp.path());
  const Model m = cantilever(20);
  const AssembledModel sys = assemble(m);
  const ModalResult fresh = modal_analysis(m, sys, lowest(6), &cache);
  const fs::path file = entries(tmp.path()).at(0);
  const std::string key = file.stem().string();
  const auto size = fs::file_size(file);
  // One flipped bit inside the mode shapes (the second half of the file).
  flip_bit(file, size / 2);
  EXPECT_FALSE(readable(cache, key));
  expect_identical(fresh, modal_analysis(m, sys, lowest(6), &cache));
  // The recomputed entry replaced the damaged one.
  EXPECT_TRUE(readable(cache, key));
  // One flipped bit in the mode table (eigenvalues: just past the 96-byte header).
  flip_bit(file, 100);
  EXPECT_FALSE(cache.open(key).has_value());
  expect_identical(fresh, modal_analysis(m, sys, lowest(6), &cache));
  EXPECT_TRUE(readable(cache, key));
  fs::resize_file(file, size - 100);
  EXPECT_FALSE(cache.open(key).has_value());
  expect_identical(fresh, modal_analysis(m, sys, lowest(6), &cache));
  fs::resize_file(file, 10);
  EXPECT_FALSE(cache.open(key).has_value());
  expect_identical(fresh, modal_analysis(m, sys, lowest(6), &cache));
  EXPECT_TRUE(readable(cache, key));
}

/// Shapes of the DOFs in `dofs` only, as a run asks for them.
ModalRequest rows_of(int count, std::vector<int> dofs) {
  ModalRequest r = lowest(count);
  r.shapes.matrices = false;
  r.shapes.dofs = std::move(dofs);
  return r;
}

TEST(ModeCache, RowsAreTheFullShapesRowsBitForBit) {
  // A run's rows, from a fresh solve and from the cache, are exactly the rows of the
  // full-DOF shapes; the per-mode data are those of the full result; and the translation
  // bound is the largest |phi| over the translational DOFs, computed here independently.
  TempDir tmp;
  const ModeCache cache(tmp.path());
  const Model m = cantilever(30);
  const AssembledModel sys = assemble(m);
  const ModalResult full = modal_analysis(m, sys, lowest(8));
  const std::vector<int> dofs = {177, 2, 3, 60, 61, 62, 150, 8};  // any order
  const ModalResult fresh = modal_analysis(m, sys, rows_of(8, dofs), &cache);
  const ModalResult read = modal_analysis(m, sys, rows_of(8, dofs), &cache);
  ASSERT_EQ(entries(tmp.path()).size(), 1u);
  for (const ModalResult* r : {&fresh, &read}) {
    EXPECT_EQ(r->shapes.size(), 0);
    EXPECT_EQ(r->shapes_full.size(), 0);
    ASSERT_EQ(r->rows.modes(), 8);
    EXPECT_EQ(
        std::count_if(r->rows.column.begin(), r->rows.column.end(), [](int c) { return c >= 0; }),
        static_cast<long>(dofs.size()));
    EXPECT_FALSE(r->rows.has(4));
    EXPECT_FALSE(r->rows.complete());
    for (int dof : dofs) {
      ASSERT_TRUE(r->rows.has(dof));
      for (int k = 0; k < 8; ++k)
        EXPECT_EQ(r->rows.by_dof()(k, r->rows.column[static_cast<std::size_t>(dof)]),
                  full.shapes_full(dof, k))
            << dof << " " << k;
    }
    EXPECT_TRUE(r->omega == full.omega);
    EXPECT_TRUE(r->effective_mass == full.effective_mass);
    EXPECT_EQ(r->dominant_direction, full.dominant_direction);
    for (int k = 0; k < 8; ++k) {
      double largest = 0;
      for (Eigen::Index dof = 0; dof < full.shapes_full.rows(); ++dof)
        if (dof % kDofsPerNode < 3) largest = std::max(largest, std::abs(full.shapes_full(dof, k)));
      EXPECT_EQ(r->max_translation[k], largest) << k;
    }
    // A point's value through the rows is the value through the full shapes.
    const DofWeights w = {{60, 0.25}, {62, -0.5}, {150, 0.75}};
    for (int k = 0; k < 8; ++k) EXPECT_EQ(mode_at(*r, w, k), mode_at(full, w, k));
    EXPECT_THROW(mode_at(*r, {{4, 1.0}}, 0), Error);
  }
}

TEST(ModeCache, APartialReadChecksTheBlocksItReads) {
  // A damaged block is detected by a read that needs it, however few rows it reads, and
  // the modes are then recomputed; a read that needs only sound blocks still succeeds.
  const StoredEntry e(30, 8);  // 31 nodes, 186 full DOFs: 31 blocks of 6
  const int block = ModeCache::block_dofs();
  ASSERT_GE(e.sys.full_size(), 3 * block);
  // Damage DOF 2 * block + 1.
  flip_bit(e.file, e.shapes_at + sizeof(double) * (8 * (2 * block + 1) + 3));
  {
    auto entry = e.cache.open(e.key);
    ASSERT_TRUE(entry.has_value());  // the table is sound
    Eigen::MatrixXd rows;
    EXPECT_TRUE(entry->read_rows({0, block + 5}, 8, rows));
    EXPECT_EQ(rows(3, 1), e.full.shapes_full(block + 5, 3));
    EXPECT_FALSE(entry->read_rows({2 * block + 4}, 8, rows));  // same block, another row
    ModeRows mapped;
    EXPECT_TRUE(entry->map_rows({0, block + 5}, 8, mapped));
    EXPECT_EQ(mapped.by_dof()(3, mapped.column[static_cast<std::size_t>(block + 5)]),
              e.full.shapes_full(block + 5, 3));
    EXPECT_FALSE(entry->map_rows({2 * block + 4}, 8, mapped));
    EXPECT_FALSE(entry->map_rows({0, 2 * block + 1}, 8, mapped));  // a checked block first
  }
  const ModalResult again =
      modal_analysis(e.model, e.sys, rows_of(8, {0, 2 * block + 4}), &e.cache);
  EXPECT_EQ(mode_at(again, {{2 * block + 4, 1.0}}, 5), e.full.shapes_full(2 * block + 4, 5));
  EXPECT_TRUE(readable(e.cache, e.key));  // rewritten
  // A truncated last block: the entry no longer has its size.
  fs::resize_file(e.file, e.size - 16);
  EXPECT_FALSE(e.cache.open(e.key).has_value());
  const ModalResult third =
      modal_analysis(e.model, e.sys, rows_of(8, {e.sys.full_size() - 1}), &e.cache);
  EXPECT_EQ(mode_at(third, {{e.sys.full_size() - 1, 1.0}}, 7),
            e.full.shapes_full(e.sys.full_size() - 1, 7));
  EXPECT_TRUE(readable(e.cache, e.key));
}

TEST(ModeCache, MappedRowsAreTheReadRowsAndOutliveTheirEntry) {
  // map_rows views the entry's file in place: the bits read_rows copies, each DOF asked for
  // at its own column, and a view that stays valid after the entry, the cache and the
  // file's name are gone (the mapping holds the file's pages). A view that outlived its
  // mapping would fault here, and under AddressSanitizer a freed buffer would be reported.
  const std::vector<int> dofs = {150, 7, 8, 61};
  ModeRows mapped;
  Eigen::MatrixXd read;
  int full_dofs = 0;
  {
    const StoredEntry e(30, 8);
    full_dofs = e.sys.full_size();
    auto entry = e.cache.open(e.key);
    ASSERT_TRUE(entry.has_value());
    ASSERT_TRUE(entry->read_rows(dofs, 6, read));
    ASSERT_TRUE(entry->map_rows(dofs, 6, mapped));
  }  // the entry, the cache and the folder with the file are gone
  ASSERT_EQ(mapped.modes(), 6);
  ASSERT_EQ(mapped.column.size(), static_cast<std::size_t>(full_dofs));
  for (int dof = 0; dof < full_dofs; ++dof) {
    const bool asked = std::find(dofs.begin(), dofs.end(), dof) != dofs.end();
    EXPECT_EQ(mapped.column[static_cast<std::size_t>(dof)], asked ? dof : -1) << dof;
  }
  for (std::size_t k = 0; k < dofs.size(); ++k)
    for (int mode = 0; mode < 6; ++mode)
      EXPECT_EQ(mapped.by_dof()(mode, mapped.column[static_cast<std::size_t>(dofs[k])]),
                read(mode, static_cast<Eigen::Index>(k)))
          << dofs[k] << " " << mode;
  EXPECT_FALSE(mapped.complete());
  // The leading modes share the mapping; a compact copy owns just the asked DOFs' rows.
  const ModeRows first = mapped.leading(2);
  EXPECT_EQ(first.modes(), 2);
  EXPECT_EQ(first.by_dof().data(), mapped.by_dof().data());
  const ModeRows own = mapped.compact(3);
  ASSERT_EQ(own.by_dof().rows(), 3);
  ASSERT_EQ(own.by_dof().cols(), static_cast<Eigen::Index>(dofs.size()));
  EXPECT_EQ(own.by_dof()(2, own.column[61]), read(2, 3));
  EXPECT_EQ(own.column[4], -1);
}

TEST(ModeCache, AnOpenEntryReadsItsOwnFileWhenAnotherIsRenamedOverIt) {
  // Two runs share a cache: one may store (rename) an entry while another has it open. The
  // open entry's table, mapped rows and read rows all come from the file it opened, so
  // they stay consistent; the next open sees the new file.
  const StoredEntry e(30, 8);
  auto entry = e.cache.open(e.key);
  ASSERT_TRUE(entry.has_value());
  // A damaged copy renamed over the entry: every shape block has a flipped bit.
  const fs::path other = e.tmp.path() / "other";
  fs::copy_file(e.file, other);
  for (std::uintmax_t at = e.shapes_at; at < e.size;
       at += sizeof(double) * 8 * ModeCache::block_dofs())
    flip_bit(other, at + 2);
  fs::rename(other, e.file);
  const int n = e.sys.full_size();
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
  ModeRows mapped;
  ASSERT_TRUE(entry->map_rows(all, 8, mapped));
  EXPECT_TRUE(mapped.complete());
  EXPECT_TRUE(Eigen::MatrixXd(mapped.by_dof().transpose()) == e.full.shapes_full);
  Eigen::MatrixXd rows;
  EXPECT_TRUE(entry->read_rows(all, 8, rows));
  EXPECT_FALSE(readable(e.cache, e.key));  // a fresh open reads the damaged file
}

TEST(ModeCache, AnEntryOfTheFirstFormatIsAMiss) {
  // Format 1 held the raw eigenpairs: under the new key's name (as if the key had not
  // changed) it is refused by its version, and the modes are computed again.
  TempDir tmp;
  const ModeCache cache(tmp.path());
  const Model m = cantilever(10);
  const AssembledModel sys = assemble(m);
  const ModalResult fresh = modal_analysis(m, sys, lowest(4), &cache);
  const fs::path file = entries(tmp.path()).at(0);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    const std::uint32_t version = 1;
    f.seekp(8);
    f.write(reinterpret_cast<const char*>(&version), sizeof version);
  }
  EXPECT_FALSE(cache.open(file.stem().string()).has_value());
  expect_identical(fresh, modal_analysis(m, sys, lowest(4), &cache));
  EXPECT_TRUE(readable(cache, file.stem().string()));
}

TEST(ModeCache, AFormatOneEntryIsConvertedToTheFreshResult) {
  // An older cache holds the raw eigenpairs under the version-1 key: they are read and
  // post-processed (no solve) into exactly the fresh result, which is stored as format 2.
  TempDir tmp;
  const ModeCache cache(tmp.path());
  const Model m = cantilever(20);
  const AssembledModel sys = assemble(m);
  const ModalResult fresh = modal_analysis(m, sys, lowest(6));
  // The request texts as modal.cpp forms them for lowest(6) (count 6, no limit, shift -1):
  // format 1 was written by solver version 1, format 2 is keyed by today's version 3.
  const std::string request1 = "sliced-lanczos-1 count=6 lambda_max=0x0p+0 shift=-0x1p+0";
  const std::string request = "sliced-lanczos-3 count=6 lambda_max=0x0p+0 shift=-0x1p+0";
  const std::string old_key = ModeCache::format1_key(sys.K, sys.M, request1);
  EXPECT_NE(old_key, ModeCache::key(sys.K, sys.M, request1));
  // Raw pairs with the sign convention undone on mode 2 and eigenvalues scaled: the
  // conversion must apply the convention and use these values (so no solve happened).
  ModeCache::Format1Pairs pairs{fresh.omega.array().square().matrix() * 4.0, fresh.shapes};
  pairs.vectors.col(2) *= -1.0;
  cache.store_format1(old_key, pairs);
  const ModalResult converted = modal_analysis(m, sys, lowest(6), &cache);
  for (Eigen::Index k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(converted.omega[k], 2.0 * fresh.omega[k]);
  EXPECT_TRUE(converted.shapes == fresh.shapes);
  EXPECT_TRUE(converted.shapes_full == fresh.shapes_full);
  EXPECT_EQ(converted.dominant_direction, fresh.dominant_direction);
  EXPECT_EQ(entries(tmp.path()).size(), 2u);  // the format-2 entry beside the old one
  EXPECT_TRUE(readable(cache, ModeCache::key(sys.K, sys.M, request)));
  const ModalResult again = modal_analysis(m, sys, lowest(6), &cache);  // now a format-2 hit
  EXPECT_TRUE(again.omega == converted.omega);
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

TEST(ModeCache, ModesToSolveCountsWhatAFreshSolveFindsAndNothingWhenCached) {
  // The study schedules its bridges by this estimate (longest first): it must be the
  // number of pairs the solve really computes, and zero once the cache holds them.
  TempDir tmp;
  const ModeCache cache(tmp.path());
  const Model m = cantilever(30);
  const AssembledModel sys = assemble(m);
  // A frequency limit between two modes: the Sturm count below it.
  const ModalResult all = selected_modes(m, sys, {40, 0.0});
  ASSERT_GE(all.omega.size(), 20);
  const double f_limit = 0.5 * (all.frequency_hz[14] + all.frequency_hz[15]);
  const ModalSelection by_frequency{0, f_limit};
  EXPECT_EQ(modes_to_solve(sys, by_frequency), 15);
  EXPECT_EQ(modes_to_solve(sys, by_frequency, &cache), 15);
  const ModalResult solved = selected_modes(m, sys, by_frequency, &cache);
  EXPECT_EQ(solved.omega.size(), 15);
  EXPECT_EQ(modes_to_solve(sys, by_frequency, &cache), 0);  // now a hit
  // A count: that many (at least the ten always reported), not limited by a frequency.
  EXPECT_EQ(modes_to_solve(sys, {12, 0.0}, &cache), 12);
  EXPECT_EQ(modes_to_solve(sys, {4, 0.0}), 10);
  // A stiffer cantilever has fewer modes below the same limit.
  const AssembledModel stiff = assemble(cantilever(30, 4.0));
  EXPECT_LT(modes_to_solve(stiff, by_frequency), 15);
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
