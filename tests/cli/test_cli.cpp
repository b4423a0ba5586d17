// Runs the real `vbi` executable and checks the command-line part of the results
// contract (/work/shared/spec/results-contract.md): exit codes 0 / 2, messages that
// name file:line:column and the key path, and the files `vbi run` writes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "vbi/core/version.h"
#include "vbi_process.h"

namespace {

namespace fs = std::filesystem;

const fs::path kSource = VBI_TEST_SOURCE_DIR;

using Result = vbi::test::Process;
using vbi::test::slurp;
using vbi::test::TempDir;

// Runs VBI_EXE with `args` (no shell), stdout and stderr captured.
Result run_vbi(const std::vector<std::string>& args) { return vbi::test::run_vbi(args); }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A valid single-case scene in the verification format (the Yang & Yau beam, see
// scenes/verification/yang-yau-sprung-mass.toml), one line per entry so a test can
// replace a line and know its number.
std::vector<std::string> valid_scene_lines() {
  return {
      "title = \"cli test scene\"",
      "[bridge]",
      "type = \"simple-beam\"",
      "length_m = 25.0",
      "E_Pa = 2.87e9",
      "I_m4 = 2.9",
      "mass_per_length_kg_m = 2303.0",
      "elements = 10",
      "[[vehicles]]",
      "preset = \"sprung-mass\"",
      "speed_km_h = 100.0",
      "[analysis]",
      "modes = 4",
      "[render]",
      "enabled = false",
  };
}

// 1-based number of the line that starts with `prefix`.
int line_of(const std::vector<std::string>& lines, const std::string& prefix) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(prefix, 0) == 0) return static_cast<int>(i) + 1;
  ADD_FAILURE() << "no line starts with " << prefix;
  return 0;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Replaces the line starting with `prefix` by `replacement`; returns its line number.
int replace_line(std::vector<std::string>& lines, const std::string& prefix,
                 const std::string& replacement) {
  int n = line_of(lines, prefix);
  if (n > 0) lines[static_cast<std::size_t>(n) - 1] = replacement;
  return n;
}

// ---------------------------------------------------------------------------
// Help and version

TEST(CliHelp, TopLevelHelpListsTheSubcommands) {
  Result r = run_vbi({"--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* cmd : {"run", "modal", "validate", "report"})
    EXPECT_TRUE(contains(r.out, cmd)) << "--help does not list " << cmd << ":\n" << r.out;
}

TEST(CliHelp, VersionPrintsTheProjectVersion) {
  Result r = run_vbi({"--version"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out + r.err, vbi::kVersion)) << r.out << r.err;
}

TEST(CliHelp, EverySubcommandHasHelp) {
  for (const char* cmd : {"run", "modal", "validate", "report"}) {
    Result r = run_vbi({cmd, "--help"});
    EXPECT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
    EXPECT_TRUE(contains(r.out, cmd)) << cmd << " --help:\n" << r.out;
  }
}

TEST(CliHelp, UnknownSubcommandIsBadInput) {
  Result r = run_vbi({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------
// validate

TEST(CliValidate, VerificationSceneIsValid) {
  Result r = run_vbi({"validate", (kSource / "scenes/verification/paper-two-axle.toml").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "valid")) << r.out;
}

TEST(CliValidate, TestSceneIsValid) {
  TempDir dir;
  fs::path scene = dir.write("ok.toml", joined(valid_scene_lines()));
  Result r = run_vbi({"validate", scene.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliValidate, MalformedTomlNamesLineAndColumn) {
  TempDir dir;
  auto lines = valid_scene_lines();
  // An unterminated table header: the parser stops at the end of this line.
  const std::string bad = "[analysis";
  int line = replace_line(lines, "[analysis]", bad);
  fs::path scene = dir.write("bad.toml", joined(lines));
  Result r = run_vbi({"validate", scene.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const std::string where = scene.string() + ":" + std::to_string(line) + ":";
  EXPECT_TRUE(contains(r.err, where)) << "expected " << where << "COL in:\n" << r.err;
  // The column follows the line number and lies on the bad line (1-based, at most one
  // past its end, where the missing ']' belongs).
  auto pos = r.err.find(where);
  ASSERT_NE(pos, std::string::npos);
  int col = std::atoi(r.err.c_str() + pos + where.size());
  EXPECT_GE(col, 1);
  EXPECT_LE(col, static_cast<int>(bad.size()) + 1);
  EXPECT_TRUE(contains(r.err, "malformed TOML")) << r.err;
}

TEST(CliValidate, WrongTypeNamesFileLineColumnAndKeyPath) {
  TempDir dir;
  auto lines = valid_scene_lines();
  int line = replace_line(lines, "length_m", "length_m = \"long\"");
  fs::path scene = dir.write("type.toml", joined(lines));
  Result r = run_vbi({"validate", scene.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  // The value starts in column 12 (after `length_m = `).
  const std::string expected = scene.string() + ":" + std::to_string(line) +
                               ":12: bridge.length_m: expected a number > 0 (m), got the "
                               "string \"long\"";
  EXPECT_TRUE(contains(r.err, expected)) << "expected " << expected << " in:\n" << r.err;
}

TEST(CliValidate, OutOfRangeNamesFileLineColumnAndKeyPath) {
  TempDir dir;
  auto lines = valid_scene_lines();
  int line = replace_line(lines, "speed_km_h", "speed_km_h = -3.0");
  fs::path scene = dir.write("range.toml", joined(lines));
  Result r = run_vbi({"validate", scene.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const std::string expected =
      scene.string() + ":" + std::to_string(line) + ":14: vehicles[0].speed_km_h: expected";
  EXPECT_TRUE(contains(r.err, expected)) << "expected " << expected << " in:\n" << r.err;
  EXPECT_TRUE(contains(r.err, "got -3")) << r.err;
}

TEST(CliValidate, UnknownKeySuggestsTheKnownOne) {
  TempDir dir;
  auto lines = valid_scene_lines();
  int line = replace_line(lines, "I_m4", "I_m5 = 2.9");
  // I_m4 is required: keep it so the only problem is the unknown key.
  lines.insert(lines.begin() + line, "I_m4 = 2.9");
  fs::path scene = dir.write("unknown.toml", joined(lines));
  Result r = run_vbi({"validate", scene.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  // An unknown key is reported where the key itself starts.
  const std::string expected =
      scene.string() + ":" + std::to_string(line) + ":1: bridge.I_m5: unknown key";
  EXPECT_TRUE(contains(r.err, expected)) << "expected " << expected << " in:\n" << r.err;
  EXPECT_TRUE(contains(r.err, "did you mean \"I_m4\"")) << r.err;
}

TEST(CliValidate, MissingFileIsBadInput) {
  TempDir dir;
  const fs::path missing = dir.path() / "no-such-scene.toml";
  Result r = run_vbi({"validate", missing.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, missing.string())) << r.err;
}

TEST(CliValidate, ExtendsCycleNamesTheReferencingLine) {
  TempDir dir;
  // a.toml -> b.toml -> a.toml; the cycle closes at the `extends` of b.toml, line 2.
  dir.write("a.toml", "extends = \"b.toml\"\n" + joined(valid_scene_lines()));
  fs::path b = dir.write("b.toml", "# base\nextends = \"a.toml\"\n");
  Result r = run_vbi({"validate", (dir.path() / "a.toml").string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const std::string expected = b.string() + ":2:11: extends: extends cycle";
  EXPECT_TRUE(contains(r.err, expected)) << "expected " << expected << " in:\n" << r.err;
}

// ---------------------------------------------------------------------------
// report

TEST(CliReport, FolderWithoutSummaryIsBadInput) {
  TempDir dir;
  Result r = run_vbi({"report", dir.path().string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "summary.json")) << r.err;
}

// ---------------------------------------------------------------------------
// run

TEST(CliRun, SprungMassWritesTheContractFiles) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  Result r = run_vbi({"run", (kSource / "scenes/verification/yang-yau-sprung-mass.toml").string(),
                      "--out", out.string(), "--no-render", "--no-report", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;

  const fs::path summary_file = out / "summary.json";
  ASSERT_TRUE(fs::exists(summary_file));
  nlohmann::json summary = nlohmann::json::parse(slurp(summary_file));
  ASSERT_TRUE(summary.contains("cases"));
  ASSERT_EQ(summary["cases"].size(), 1u);
  const auto& c = summary["cases"][0];
  const std::string name = c.at("name").get<std::string>();
  EXPECT_EQ(name, "yang-yau-sprung-mass");  // a single scene's case is named after the file

  // A downward load deflects the deck downward (positive up) and the moving mass
  // amplifies the static deflection (Yang & Yau 1997 show a dynamic amplification above 1).
  const auto& mid = c.at("probes").at("midspan");
  EXPECT_LT(mid.at("deflection_min_m").get<double>(), 0.0);
  EXPECT_GT(mid.at("daf").get<double>(), 1.0);
  // On a smooth road the dynamic tyre force stays far below the static 5.75 t load.
  EXPECT_EQ(c.at("vehicles").at(0).at("contact_losses").get<int>(), 0);

  const auto& f = c.at("modal").at("frequencies_hz");
  ASSERT_GE(f.size(), 10u);
  for (std::size_t i = 1; i < f.size(); ++i)
    EXPECT_LE(f[i - 1].get<double>(), f[i].get<double>()) << "frequencies_hz[" << i << "]";

  const fs::path history = out / "histories" / (name + ".csv");
  ASSERT_TRUE(fs::exists(history)) << history;
  std::ifstream in(history);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t_s,midspan.w_m,midspan.v_m_s,midspan.a_m_s2", 0), 0u) << header;

  // Files are written atomically: no temporary file may survive a successful run.
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_FALSE(contains(e.path().filename().string(), ".tmp")) << e.path();
}

// ---------------------------------------------------------------------------
// Nothing written or deleted outside --out (issue 17, item 1)

// The test scene with rendering on at a tiny size, so frames and an animation are made.
std::vector<std::string> rendering_scene_lines() {
  auto lines = valid_scene_lines();
  replace_line(lines, "enabled = false", "width_px = 32\nheight_px = 18\nfps = 2\nmsaa = 1");
  return lines;
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

TEST(CliSafety, AbsoluteSceneNameIsBadInputAndLeavesThatFolderAlone) {
  TempDir dir;
  const fs::path victim = dir.path() / "victim";
  fs::create_directories(victim);
  std::ofstream(victim / "keep.txt") << "precious\n";
  auto lines = rendering_scene_lines();
  lines.insert(lines.begin(), "name = \"" + victim.string() + "\"");
  fs::path scene = dir.write("n.toml", joined(lines));

  Result v = run_vbi({"validate", scene.string()});
  EXPECT_EQ(v.exit_code, 2) << v.out << v.err;
  EXPECT_TRUE(contains(v.err, scene.string() + ":1:8: name: ")) << v.err;

  Result r = run_vbi({"run", scene.string(), "--out", (dir.path() / "out").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(fs::exists(victim / "keep.txt"));
  EXPECT_EQ(files_in(victim), 1u);
}

TEST(CliSafety, StudyCaseNamedDotDotIsBadInputAndCannotEmptyOut) {
  TempDir dir;
  auto lines = rendering_scene_lines();
  lines.push_back("[[cases]]");
  lines.push_back("name = \"..\"");
  const std::string text = joined(lines);
  fs::path scene = dir.write("study.toml", text);
  const int line = static_cast<int>(std::count(text.begin(), text.end(), '\n'));

  Result v = run_vbi({"validate", scene.string()});
  EXPECT_EQ(v.exit_code, 2) << v.out << v.err;
  EXPECT_TRUE(contains(v.err, scene.string() + ":" + std::to_string(line) + ":8: cases[0].name: "))
      << v.err;

  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  std::ofstream(out / "mine.txt") << "not vbi's\n";
  for (int run = 0; run < 2; ++run) {
    Result r = run_vbi({"run", scene.string(), "--out", out.string(), "--quiet"});
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_TRUE(fs::exists(out / "mine.txt")) << "run " << run;
  }
}

TEST(CliSafety, RerunRemovesOnlyVbisOwnFrames) {
  TempDir dir;
  auto lines = rendering_scene_lines();
  lines.insert(lines.begin(), "name = \"frames-test\"");
  fs::path scene = dir.write("f.toml", joined(lines));
  const fs::path out = dir.path() / "out";
  const fs::path frames = out / "frames" / "frames-test";
  fs::create_directories(frames);
  std::ofstream(frames / "notes.txt") << "mine\n";
  std::ofstream(frames / "frame_99999.png") << "stale\n";
  Result r = run_vbi({"run", scene.string(), "--out", out.string(), "--no-report", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(frames / "notes.txt"));
  EXPECT_FALSE(fs::exists(frames / "frame_99999.png"));
  EXPECT_TRUE(fs::exists(frames / "frame_00000.png"));
}

// ---------------------------------------------------------------------------
// Nonsense that used to pass with exit code 0 (issue 17, item 4)

TEST(CliValidate, NonsenseValuesAreLocatedBadInput) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases{
      {"elements", "elements = 10\narea_m2 = 1e-300"},             // a near-mechanism
      {"E_Pa", "E_Pa = 1e308"},                                    // E I overflows to inf
      {"modes", "modes = 4\ndt_s = 1"},                            // the crossing is one step
      {"speed_km_h", "speed_km_h = 100.0\nstart_m = 40.0"},        // past the deck end
      {"speed_km_h", "speed_km_h = 100.0\nname = \"a\\u0000b\""},  // NUL in a name
  };
  for (const auto& [prefix, replacement] : cases) {
    auto lines = valid_scene_lines();
    replace_line(lines, prefix, replacement);
    fs::path scene = dir.write("nonsense.toml", joined(lines));
    Result r = run_vbi({"validate", scene.string()});
    EXPECT_EQ(r.exit_code, 2) << replacement << ": " << r.out << r.err;
    EXPECT_TRUE(contains(r.err, scene.string() + ":")) << replacement << ": " << r.err;
  }
}

TEST(CliValidate, VehicleStartingOnTheDeckIsAWarning) {
  TempDir dir;
  auto lines = valid_scene_lines();
  int line = replace_line(lines, "speed_km_h", "speed_km_h = 100.0\nstart_m = 5.0") + 1;
  fs::path scene = dir.write("on-deck.toml", joined(lines));
  Result r = run_vbi({"validate", scene.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, scene.string() + ":" + std::to_string(line) +
                                  ":11: vehicles[0].start_m: the vehicle starts on the deck"))
      << r.err;
}

// ---------------------------------------------------------------------------
// The results folder as a whole (issue 17, items 5 and 6)

TEST(CliRun, OutThatIsAFileIsBadInputBeforeSolving) {
  TempDir dir;
  fs::path scene = dir.write("ok.toml", joined(valid_scene_lines()));
  fs::path file = dir.write("taken", "a file\n");
  Result r = run_vbi({"run", scene.string(), "--out", file.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "exists and is not a folder")) << r.err;
  EXPECT_FALSE(contains(r.out, "w_min")) << "solved before checking --out:\n" << r.out;
  EXPECT_EQ(slurp(file), "a file\n");
}

// Runs vbi with `args` while this process holds the output folder's lock, as another
// vbi run writing there would.
Result run_vbi_while_locked(const fs::path& out, const std::vector<std::string>& args) {
  fs::create_directories(out);
  const int fd = ::open((out / ".vbi-lock").c_str(), O_RDWR | O_CREAT, 0644);
  if (fd < 0 || ::flock(fd, LOCK_EX) != 0) {
    ADD_FAILURE() << "cannot lock " << out;
    if (fd >= 0) ::close(fd);
    return {};
  }
  Result r = run_vbi(args);
  ::close(fd);
  return r;
}

TEST(CliRun, LockedOutIsBadInput) {
  TempDir dir;
  fs::path scene = dir.write("ok.toml", joined(valid_scene_lines()));
  const fs::path out = dir.path() / "out";
  Result r = run_vbi_while_locked(out, {"run", scene.string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "another vbi run is writing there")) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(CliRun, FailedRerunLeavesThePreviousResultsWhole) {
  TempDir dir;
  fs::path scene = dir.write("case.toml", joined(valid_scene_lines()));
  const fs::path out = dir.path() / "out";
  Result first = run_vbi({"run", scene.string(), "--out", out.string(), "--no-report", "--quiet"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string summary = slurp(out / "summary.json");
  const std::string history = slurp(out / "histories" / "case.csv");
  // The same case, now too long for the work limit once its modes fix the time step: it
  // fails after the output folder was opened.
  auto lines = valid_scene_lines();
  replace_line(lines, "preset", "preset = \"moving-force\"");
  replace_line(lines, "speed_km_h", "speed_m_s = 1e-6");
  dir.write("case.toml", joined(lines));
  Result second = run_vbi({"run", scene.string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_EQ(slurp(out / "summary.json"), summary);
  EXPECT_EQ(slurp(out / "histories" / "case.csv"), history);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string().rfind(".vbi-staging-", 0), 0u) << e.path();
}

TEST(CliRun, LeftoversOfAKilledRunAreRemovedAndNothingElse) {
  TempDir dir;
  fs::path scene = dir.write("ok.toml", joined(valid_scene_lines()));
  const fs::path out = dir.path() / "out";
  fs::create_directories(out / ".vbi-staging-99999" / "histories");
  std::ofstream(out / ".vbi-staging-99999" / "histories" / "x.csv") << "half\n";
  fs::create_directories(out / "histories");
  std::ofstream(out / "histories" / ".ok.tmp4242-0.csv") << "half\n";
  std::ofstream(out / ".summary.tmp4242-1.json") << "{";
  std::ofstream(out / ".mine") << "user's\n";
  std::ofstream(out / "notes.tmp") << "user's\n";
  Result r = run_vbi({"run", scene.string(), "--out", out.string(), "--no-report", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / ".vbi-staging-99999"));
  EXPECT_FALSE(fs::exists(out / "histories" / ".ok.tmp4242-0.csv"));
  EXPECT_FALSE(fs::exists(out / ".summary.tmp4242-1.json"));
  EXPECT_TRUE(fs::exists(out / ".mine"));
  EXPECT_TRUE(fs::exists(out / "notes.tmp"));
  EXPECT_TRUE(fs::exists(out / "histories" / "ok.csv"));
}

// vbi modal writes through the same locked, staged output folder as vbi run (issue 16):
// a folder another run holds is bad input and gets nothing, a finished run leaves its
// files and no staging folder.
TEST(CliModal, WritesThroughTheStagedOutputFolder) {
  TempDir dir;
  fs::path scene = dir.write("ok.toml", joined(valid_scene_lines()));
  const fs::path out = dir.path() / "out";
  Result locked =
      run_vbi_while_locked(out, {"modal", scene.string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(locked.exit_code, 2) << locked.out << locked.err;
  EXPECT_TRUE(contains(locked.err, "another vbi run is writing there")) << locked.err;
  EXPECT_FALSE(fs::exists(out / "modes.json"));

  Result r = run_vbi({"modal", scene.string(), "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto modes = nlohmann::json::parse(slurp(out / "modes.json"));
  EXPECT_FALSE(modes.empty());
  EXPECT_TRUE(fs::is_directory(out / "modes"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string().rfind(".vbi-staging-", 0), 0u) << e.path();
}

}  // namespace
