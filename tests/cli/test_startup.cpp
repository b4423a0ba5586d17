// Start-up: the vbi executable opens Mesa (and LLVM behind it) and CHOLMOD (and
// OpenBLAS) only when it draws a frame or factors a matrix. What a process maps is
// read from the dynamic loader's own log (LD_DEBUG=files), not timed: speed goes in
// bench/. A machine without Mesa still runs numbers only, and a run that needs frames
// stops before the solve, naming the Debian package.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "vbi_process.h"

namespace {

namespace fs = std::filesystem;
using vbi::test::run_vbi;
using vbi::test::TempDir;

const fs::path kSource = VBI_TEST_SOURCE_DIR;

bool loads(const std::string& loader_log, const std::string& library) {
  return loader_log.find("file=" + library) != std::string::npos;
}

TEST(CliStartup, VersionLoadsNeitherMesaNorCholmod) {
  const auto r = run_vbi({"--version"}, {"LD_DEBUG=files"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(loads(r.err, "libstdc++.so.6")) << "no loader log: " << r.err;
  EXPECT_FALSE(loads(r.err, "libOSMesa.so.8"));
  EXPECT_FALSE(loads(r.err, "libLLVM"));
  EXPECT_FALSE(loads(r.err, "libcholmod.so.3"));
  EXPECT_FALSE(loads(r.err, "libopenblas"));
  // Open MPI is opened under mpirun only (src/cli/src/mpi_on_demand.cpp).
  EXPECT_FALSE(loads(r.err, "libmpi"));
  EXPECT_FALSE(loads(r.err, "libopen-pal"));
}

TEST(CliStartup, ValidateLoadsNeitherMesaNorCholmod) {
  const auto r =
      run_vbi({"validate", (kSource / "scenes/verification/paper-two-axle.toml").string()},
              {"LD_DEBUG=files"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(loads(r.err, "libOSMesa.so.8"));
  EXPECT_FALSE(loads(r.err, "libcholmod.so.3"));
}

// The paper's two-axle beam (239 DOFs) is below linsolve::CholmodFactor's 2,000-row limit:
// its factors are Eigen's, so a numbers-only run opens neither Mesa nor CHOLMOD.
TEST(CliStartup, SmallNumbersOnlyRunLoadsNeitherMesaNorCholmod) {
  TempDir dir;
  const auto r =
      run_vbi({"run", (kSource / "scenes/verification/paper-two-axle.toml").string(), "--out",
               (dir.path() / "out").string(), "--no-render", "--no-report", "--no-cache"},
              {"LD_DEBUG=files"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(loads(r.err, "libcholmod.so.3"));
  EXPECT_FALSE(loads(r.err, "libopenblas"));
  EXPECT_FALSE(loads(r.err, "libOSMesa.so.8"));
  EXPECT_FALSE(loads(r.err, "libmpi"));  // not started by mpirun
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "summary.json"));
}

// The same beam with 400 elements (2,399 DOFs) is above it: CHOLMOD is opened on demand,
// and it works.
TEST(CliStartup, LargerNumbersOnlyRunLoadsCholmodButNotMesa) {
  TempDir dir;
  std::ifstream in(kSource / "scenes/verification/paper-two-axle.toml");
  std::string text, line;
  while (std::getline(in, line)) text += (line == "elements = 40" ? "elements = 400" : line) + "\n";
  ASSERT_NE(text.find("elements = 400"), std::string::npos);
  const auto r =
      run_vbi({"run", dir.write("fine.toml", text).string(), "--out", (dir.path() / "out").string(),
               "--no-render", "--no-report", "--no-cache"},
              {"LD_DEBUG=files"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(loads(r.err, "libcholmod.so.3"));
  EXPECT_FALSE(loads(r.err, "libOSMesa.so.8"));
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "summary.json"));
}

// The Yang & Yau beam (scenes/verification/yang-yau-sprung-mass.toml) with frames on.
fs::path scene_with_frames(const fs::path& dir) {
  std::ifstream in(kSource / "scenes/verification/yang-yau-sprung-mass.toml");
  std::string text, line;
  while (std::getline(in, line)) {
    if (line == "enabled = false") line = "enabled = true\nwidth_px = 32\nheight_px = 32";
    text += line + "\n";
  }
  const fs::path scene = dir / "frames.toml";
  std::ofstream(scene) << text;
  return scene;
}

TEST(CliStartup, WithoutMesaNumbersOnlyStillRun) {
  TempDir dir;
  const auto r = run_vbi({"run", scene_with_frames(dir.path()).string(), "--out",
                          (dir.path() / "out").string(), "--no-render", "--no-report"},
                         {"VBI_OSMESA_LIBRARY=libvbi-test-no-such-mesa.so.1"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "summary.json"));
}

TEST(CliStartup, WithoutMesaFramesFailBeforeTheSolveNamingThePackage) {
  TempDir dir;
  const auto r = run_vbi({"run", scene_with_frames(dir.path()).string(), "--out",
                          (dir.path() / "out").string(), "--no-report"},
                         {"VBI_OSMESA_LIBRARY=libvbi-test-no-such-mesa.so.1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("libvbi-test-no-such-mesa.so.1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Debian package libosmesa6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--no-render"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "summary.json"));
}

}  // namespace
