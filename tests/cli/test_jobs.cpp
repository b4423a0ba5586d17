// `vbi run --jobs N` must not change the answers: the same study run with one worker
// thread and with two writes the same files byte for byte (summary.json less its
// wall-clock "timing_s" entries). The study is small on purpose (two cases of the
// paper's two-axle check on a rough road, five roughness realisations each) so that it
// runs in well under a second, yet it has more tasks than threads in both phases.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "../simulation/paper_beam.h"
#include "vbi_process.h"

namespace {

namespace fs = std::filesystem;
using vbi::test::Process;
using vbi::test::run_vbi;
using vbi::test::slurp;
using vbi::test::TempDir;

// The wall-clock timings are the only part of summary.json allowed to differ.
void drop_timings(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("timing_s");
    for (auto& [key, value] : j.items()) drop_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j) drop_timings(value);
  }
}

// Every regular file under `dir`, as paths relative to it.
std::set<fs::path> files_under(const fs::path& dir) {
  std::set<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir));
  return out;
}

void write_study(const fs::path& dir) {
  // The paper's two-axle vehicle on the 30 m beam (scenes/verification/paper-two-axle.toml),
  // few modes and a coarse step to keep it quick, on a class C road.
  std::ofstream(dir / "base.toml") << "title = \"two-axle vehicle on a rough road\"\n"
                                   << vbi::test::paper_beam_bridge(40) << R"(poisson = 0.2
[[vehicles]]
preset = "two-axle-bar"
speed_m_s = 27.78
start_m = 0.0
[road.roughness]
class = "C"
seed = 7
harmonics = 40
[analysis]
representation = "modal"
modes = 4
damping_ratio = 0.0
steps_per_period = 20.0
tail_s = 0.0
[render]
enabled = false
)";
  std::ofstream(dir / "study.toml") << R"(title = "Thread-count independence"
baseline = "stiff"
[[cases]]
name = "stiff"
scene = "base.toml"
[[cases]]
name = "soft"
scene = "base.toml"
[cases.set.bridge]
E_Pa = 2.0e10
[monte_carlo]
realisations = 5
)";
}

TEST(CliJobs, OneAndTwoThreadsWriteIdenticalResults) {
  TempDir dir;
  write_study(dir.path());
  const fs::path study = dir.path() / "study.toml";
  const fs::path one = dir.path() / "jobs-1", two = dir.path() / "jobs-2";
  const Process r1 = run_vbi({"run", study.string(), "--out", one.string(), "--no-render",
                              "--no-report", "--jobs", "1", "--verbose"});
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_NE(r1.err.find("1 worker thread"), std::string::npos) << r1.err;
  const Process r2 = run_vbi({"run", study.string(), "--out", two.string(), "--no-render",
                              "--no-report", "--jobs", "2", "--verbose"});
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_NE(r2.err.find("2 worker threads"), std::string::npos) << r2.err;
  // stderr is a file here, not a terminal: no progress line, from any thread.
  EXPECT_EQ(r2.err.find('\r'), std::string::npos);

  const auto files = files_under(one);
  ASSERT_EQ(files, files_under(two));
  // Both cases' histories and road files, and the summary.
  for (const char* f : {"summary.json", "histories/stiff.csv", "histories/soft.csv",
                        "road/stiff.csv", "road/soft.csv"})
    EXPECT_TRUE(files.count(f)) << f;
  for (const auto& f : files) {
    if (f == "summary.json") continue;
    EXPECT_TRUE(slurp(one / f) == slurp(two / f)) << f << " differs between --jobs 1 and 2";
  }

  auto s1 = nlohmann::json::parse(slurp(one / "summary.json"));
  auto s2 = nlohmann::json::parse(slurp(two / "summary.json"));
  // The comparison is not vacuous: five different realisations per case were run.
  const auto& values =
      s1.at("cases").at(1).at("realisations").at("midspan").at("deflection_min_m").at("values");
  ASSERT_EQ(values.size(), 5u);
  std::set<double> distinct(values.begin(), values.end());
  EXPECT_EQ(distinct.size(), 5u);
  drop_timings(s1);
  drop_timings(s2);
  // Serialised with full round-trip precision: equal text means equal doubles.
  EXPECT_EQ(s1.dump(1), s2.dump(1));
}

}  // namespace
