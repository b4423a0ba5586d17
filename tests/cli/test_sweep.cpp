// Sweeps, shards and MPI (issue 13), on scenes/verification/speed-sweep.toml: 5 speeds x
// 2 seeds of the two-axle vehicle on the 30 m beam, about a second serially.
//  - the sweep expands into readable cases and summary.json's curves are the mean and
//    standard deviation of the case entries they name (recomputed here);
//  - bad [sweep] keys are refused with file:line:col and the key path;
//  - three shards merged equal the serial run (summary.json less timings, every file);
//    merge refuses a missing, doubled or foreign shard;
//  - `mpirun --oversubscribe -np 3` equals `--jobs 1`; a failing task and a dying rank
//    give a non-zero exit, name the task, and leave the earlier results as they were.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "vbi_process.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using vbi::test::Process;
using vbi::test::run_program;
using vbi::test::run_vbi;
using vbi::test::slurp;
using vbi::test::TempDir;

const std::string kScene = std::string(VBI_SOURCE_DIR) + "/scenes/verification/speed-sweep.toml";

void drop_timings(json& j) {
  if (j.is_object()) {
    j.erase("timing_s");
    for (auto& [key, value] : j.items()) drop_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j) drop_timings(value);
  }
}

json summary_of(const fs::path& dir) {
  json j = json::parse(slurp(dir / "summary.json"));
  drop_timings(j);
  return j;
}

std::set<fs::path> files_under(const fs::path& dir) {
  std::set<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir));
  return out;
}

// Every file but summary.json byte for byte, summary.json less its timings.
void expect_same_results(const fs::path& a, const fs::path& b) {
  ASSERT_EQ(files_under(a), files_under(b));
  for (const auto& f : files_under(a)) {
    if (f == "summary.json" || f.extension() == ".html") continue;
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  }
  EXPECT_EQ(summary_of(a), summary_of(b));
}

Process serial(const fs::path& out) {
  return run_vbi(
      {"run", kScene, "--out", out.string(), "--jobs", "1", "--no-cache", "--no-report", "-q"});
}

TEST(Sweep, ExpandsIntoNamedCasesAndCurvesPoolTheirRealisations) {
  TempDir tmp;
  const Process v = run_vbi({"validate", kScene});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("= 10 cases, 10 crossings"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("5 speed_km_h x 2 seed"), std::string::npos) << v.out;
  const Process r = serial(tmp.path() / "out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = summary_of(tmp.path() / "out");
  ASSERT_EQ(s["cases"].size(), 10u);
  EXPECT_EQ(s["cases"][0]["name"], "beam@40kmh@seed1");
  EXPECT_EQ(s["cases"][9]["name"], "beam@120kmh@seed2");
  EXPECT_TRUE(fs::exists(tmp.path() / "out/histories/beam@80kmh@seed2.csv"));
  // Seeds differ, so do the roads: the two 80 km/h crossings must not be the same run.
  EXPECT_NE(s["cases"][4]["road"]["seed"], s["cases"][5]["road"]["seed"]);
  const auto& curve = s["sweep"]["curves"][0];
  EXPECT_EQ(curve["speed_km_h"], json({40.0, 60.0, 80.0, 100.0, 120.0}));
  double worst = -1, worst_speed = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    // The two seed points at speed i, recomputed from their own entries (sample SD, n - 1).
    const double a = s["cases"][2 * i]["probes"]["midspan"]["daf"];
    const double b = s["cases"][2 * i + 1]["probes"]["midspan"]["daf"];
    const double mean = 0.5 * (a + b), sd = std::abs(a - b) / std::sqrt(2.0);
    EXPECT_NEAR(curve["daf"]["mean"][i].get<double>(), mean, 1e-12);
    EXPECT_NEAR(curve["daf"]["std"][i].get<double>(), sd, 1e-12);
    EXPECT_EQ(curve["realisations"][i], 2);
    if (mean > worst) worst = mean, worst_speed = curve["speed_km_h"][i].get<double>();
  }
  EXPECT_EQ(curve["worst"]["daf"]["speed_km_h"].get<double>(), worst_speed);
  // A static DAF near 1 at these speeds (Yang & Yau's impact factors for a 30 m span stay
  // well below 0.5): a wrong static reference would be off by orders of magnitude.
  EXPECT_GT(worst, 1.0);
  EXPECT_LT(worst, 1.6);
}

// The report of a sweep draws the curves over every point, and each per-case section at
// the one point that stands for the sweep: the scene's own speed (80 km/h; seed 1, the first
// value of the other swept key), which is point 4 of 40..120 km/h x seeds 1, 2.
TEST(Sweep, ReportShowsEveryPointInTheCurvesAndOnePointElsewhere) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  ASSERT_EQ(serial(out).exit_code, 0);
  const json s = summary_of(out);
  EXPECT_EQ(s["sweep"]["reference_point"], 4);
  const Process rep = run_vbi({"report", out.string()});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("one point of the sweep, 80 km/h, seed 1"), std::string::npos);
  EXPECT_NE(html.find("10 cases"), std::string::npos);
  // The per-case sections name the reference point's case and no other point.
  const auto after_curves = html.find("<section id=\"comfort\"");
  ASSERT_NE(after_curves, std::string::npos);
  const std::string rest = html.substr(after_curves);
  EXPECT_NE(rest.find("beam@80kmh@seed1"), std::string::npos);
  for (const char* other : {"beam@40kmh@seed1", "beam@80kmh@seed2", "beam@120kmh@seed2"})
    EXPECT_EQ(rest.find(other), std::string::npos) << other;
}

TEST(Sweep, BadKeysNameFileLineColumnAndKeyPath) {
  TempDir tmp;
  const std::string base = slurp(kScene);
  const std::string head = base.substr(0, base.find("[sweep]"));
  struct Bad {
    std::string sweep, expect;
  };
  const std::vector<Bad> cases{
      {"speed_km_h = [80, -3]\n",
       "bad.toml:39:19: sweep.speed_km_h[1]: expected a number in (0, 500]"},
      {"speed_km_h = { from = 100, to = 20, step = 10 }\n", "sweep.speed_km_h.to"},
      {"lane = [\"centre\", \"fast\"]\n", "sweep.lane[1]: case \"beam\": the bridge has no lane"},
      {"speeds = [80]\n", "sweep.speeds"},
      {"seed = [1, 1]\n", "sweep.seed[1]: 1 is listed twice"},
      {"direction = [\"up\"]\n", "sweep.direction[0]"},
      {"vehicle = [\"no-such-truck\"]\n", "sweep.vehicle[0]"},
  };
  for (const auto& c : cases) {
    const fs::path p = tmp.write("bad.toml", head + "[sweep]\n" + c.sweep);
    const Process r = run_vbi({"validate", p.string()});
    EXPECT_EQ(r.exit_code, 2) << c.sweep;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.sweep << " -> " << r.err;
    // file:line:col of the [sweep] table's line or a later one.
    EXPECT_NE(r.err.find("bad.toml:"), std::string::npos) << r.err;
  }
  // A seed sweep on a smooth road has nothing to vary.
  std::string smooth = head;
  smooth.erase(smooth.find("[road.roughness]"),
               smooth.find("[analysis]") - smooth.find("[road.roughness]"));
  const Process r =
      run_vbi({"validate", tmp.write("smooth.toml", smooth + "[sweep]\nseed = [1, 2]\n").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("smooth.toml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has no random road"), std::string::npos) << r.err;
}

TEST(Shards, MergedEqualSerialAndForeignShardsAreRefused) {
  TempDir tmp;
  ASSERT_EQ(serial(tmp.path() / "serial").exit_code, 0);
  std::vector<std::string> merge{"merge"};
  for (int k = 1; k <= 3; ++k) {
    const fs::path d = tmp.path() / ("shard" + std::to_string(k));
    const Process r = run_vbi({"run", kScene, "--shard", std::to_string(k) + "/3", "--out",
                               d.string(), "--no-cache", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(d / "summary.json"));
    merge.push_back(d.string());
  }
  std::vector<std::string> full = merge;
  full.insert(full.end(),
              {"--out", (tmp.path() / "merged").string(), "--no-cache", "--no-report", "-q"});
  const Process m = run_vbi(full);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  expect_same_results(tmp.path() / "serial", tmp.path() / "merged");

  // A shard missing, a shard twice.
  const Process missing =
      run_vbi({"merge", merge[1], merge[2], "--out", (tmp.path() / "m2").string(), "--no-cache"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no shard holds task"), std::string::npos) << missing.err;
  const Process twice = run_vbi({"merge", merge[1], merge[1], merge[2], merge[3], "--out",
                                 (tmp.path() / "m3").string(), "--no-cache"});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("is in two shards"), std::string::npos) << twice.err;
  // A shard of the same file after an edit (another speed list) belongs to another run.
  std::string text = slurp(kScene);
  text.replace(text.find("to = 120.0"), 10, "to = 100.0");
  const fs::path edited = tmp.write("speed-sweep.toml", text);
  const fs::path foreign = tmp.path() / "foreign";
  ASSERT_EQ(run_vbi({"run", edited.string(), "--shard", "1/3", "--out", foreign.string(),
                     "--no-cache", "-q"})
                .exit_code,
            0);
  const Process mixed = run_vbi({"merge", foreign.string(), merge[2], merge[3], "--out",
                                 (tmp.path() / "m4").string(), "--no-cache"});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("different scene"), std::string::npos) << mixed.err;
  // --shard out of range.
  EXPECT_EQ(
      run_vbi({"run", kScene, "--shard", "4/3", "--out", (tmp.path() / "x").string()}).exit_code,
      2);
}

#ifdef VBI_MPIEXEC
// mpirun VBI_EXE ARGS with OpenMPI's run-as-root permission (CI runs as root).
Process mpirun(int np, const std::vector<std::string>& args, const std::string& fault = "") {
  std::vector<std::string> env{"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"};
  std::vector<std::string> a{"--oversubscribe", "-np", std::to_string(np)};
  if (!fault.empty()) {
    env.push_back("VBI_MPI_FAULT=" + fault);
    a.insert(a.end(), {"-x", "VBI_MPI_FAULT"});
  }
  a.push_back(VBI_EXE);
  a.insert(a.end(), args.begin(), args.end());
  return run_program(VBI_MPIEXEC, a, env);
}

TEST(Mpi, ThreeRanksEqualOneThread) {
  TempDir tmp;
  ASSERT_EQ(serial(tmp.path() / "serial").exit_code, 0);
  const Process r = mpirun(3, {"run", kScene, "--out", (tmp.path() / "mpi").string(), "--jobs", "1",
                               "--no-cache", "--no-report", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_results(tmp.path() / "serial", tmp.path() / "mpi");
}

TEST(Mpi, FailingTaskOrDeadRankLeavesEarlierResults) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  ASSERT_EQ(serial(out).exit_code, 0);
  const std::string before = slurp(out / "summary.json");
  const auto files = files_under(out);
  const std::vector<std::string> args{"run",        kScene,        "--out", out.string(),
                                      "--no-cache", "--no-report", "-q"};
  const Process failed = mpirun(3, args, "fail:4");
  EXPECT_NE(failed.exit_code, 0);
  EXPECT_NE(failed.err.find("task 4 (case beam@80kmh@seed1, realisation 0) failed on rank"),
            std::string::npos)
      << failed.err;
  EXPECT_EQ(slurp(out / "summary.json"), before);
  EXPECT_EQ(files_under(out), files);
  const Process killed = mpirun(3, args, "kill:4");
  EXPECT_NE(killed.exit_code, 0);
  // mpirun names the rank that died; rank 0 names the tasks in flight when it survives
  // long enough to be stopped (a worker died), or was itself the one (then mpirun alone).
  EXPECT_TRUE(killed.err.find("beam@80kmh@seed1") != std::string::npos ||
              killed.err.find("rank 0") != std::string::npos)
      << killed.err;
  EXPECT_EQ(slurp(out / "summary.json"), before);
  // Only vbi's hidden leftovers of the killed run may have appeared (cleaned by the next run).
  for (const auto& f : files_under(out))
    EXPECT_TRUE(files.count(f) || f.string().rfind(".vbi-", 0) == 0) << f;
}
#endif

}  // namespace
