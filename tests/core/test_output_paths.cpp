#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"
#include "vbi/core/output_folder.h"
#include "vbi/core/output_paths.h"

namespace vbi {
namespace {

namespace fs = std::filesystem;

TEST(OutputPaths, PathComponentProblems) {
  EXPECT_EQ(path_component_problem("deck-0.35"), "");
  EXPECT_EQ(path_component_problem("my run"), "");
  const std::vector<std::string> bad_names{"",
                                           ".",
                                           "..",
                                           "-x",
                                           ".x",
                                           "a/b",
                                           "/abs",
                                           "a\\b",
                                           "a\tb",
                                           std::string("a\0b", 3),
                                           std::string(201, 'x')};
  for (const auto& bad : bad_names) EXPECT_NE(path_component_problem(bad), "") << bad;
}

TEST(OutputPaths, CsvHeaderProblems) {
  EXPECT_EQ(csv_header_problem("midspan"), "");
  EXPECT_EQ(csv_header_problem("tyres[0]"), "");
  for (const std::string bad : {"", "a,b", "a\"b", "a\nb", "a\rb"})
    EXPECT_NE(csv_header_problem(bad), "") << bad;
}

TEST(OutputPaths, PathInsideRefusesToLeaveTheRoot) {
  EXPECT_EQ(path_inside("/o", "frames/a"), fs::path("/o/frames/a"));
  EXPECT_THROW(path_inside("/o", "/etc"), Error);
  EXPECT_THROW(path_inside("/o", "frames/../.."), Error);
  EXPECT_THROW(path_inside("/o", "frames/.."), Error);  // the root itself
  EXPECT_THROW(path_inside("/o", ""), Error);
}

TEST(OutputPaths, RemoveOutputsInTouchesOnlyMatchingFilesAndNoLinkTargets) {
  std::string tmpl = (fs::temp_directory_path() / "vbi-outpaths-XXXXXX").string();
  ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
  const fs::path root = tmpl;
  fs::create_directories(root / "d" / "sub");
  fs::create_directories(root / "elsewhere");
  std::ofstream(root / "elsewhere" / "x.png") << "x";
  std::ofstream(root / "d" / "a.png") << "a";
  std::ofstream(root / "d" / "keep.txt") << "k";
  fs::create_directory_symlink(root / "elsewhere", root / "d" / "link.png");
  auto is_png = [](const std::string& n) {
    return n.size() > 4 && n.substr(n.size() - 4) == ".png";
  };
  remove_outputs_in(root, "d", is_png);
  EXPECT_FALSE(fs::exists(root / "d" / "a.png"));
  EXPECT_TRUE(fs::exists(root / "d" / "keep.txt"));
  EXPECT_FALSE(fs::exists(fs::symlink_status(root / "d" / "link.png")));  // the link went
  EXPECT_TRUE(fs::exists(root / "elsewhere" / "x.png"));                  // not its target
  EXPECT_NO_THROW(remove_outputs_in(root, "missing", is_png));
  EXPECT_THROW(remove_outputs_in(root, "../x", is_png), Error);
  fs::remove_all(root);
}

}  // namespace
}  // namespace vbi

namespace vbi {
namespace {

TEST(OutputFolderNames, TempNamesAreRecognisedAndNothingElse) {
  EXPECT_TRUE(is_vbi_temp_name(temp_name_for("/o/histories/a.csv").filename().string()));
  EXPECT_TRUE(is_vbi_temp_name(".frame_00001.tmp123-4.png"));
  EXPECT_TRUE(is_vbi_temp_name(".summary.tmp1-0.json"));
  EXPECT_TRUE(is_vbi_temp_name(".x.tmp1-0"));
  for (const char* other :
       {"a.csv", ".mine", "notes.tmp", ".a.tmp", ".a.tmpx-1.csv", ".a.tmp1-.csv", ".vbi-lock"})
    EXPECT_FALSE(is_vbi_temp_name(other)) << other;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A folder root does not have yet moves in whole (nested folders included); one it has
// takes the new files, keeps the others and loses the stale ones; either way the staging
// folder is gone afterwards and nothing else is left in root.
TEST(OutputFolder, CommitMovesNewFoldersWholeAndMergesIntoExistingOnes) {
  const fs::path root =
      fs::temp_directory_path() / ("vbi-test-commit-" + std::to_string(::getpid()));
  fs::remove_all(root);
  {
    OutputFolder out(root);
    write_file_atomic(out.staging() / "histories" / "a.csv", "a1");
    write_file_atomic(out.staging() / "frames" / "case" / "f1.png", "f1");
    write_file_atomic(out.staging() / "frames" / "case" / "f2.png", "f2");
    write_file_atomic(out.staging() / "summary.json", "{}");
    out.commit();
  }
  EXPECT_EQ(read_text(root / "histories" / "a.csv"), "a1");
  EXPECT_EQ(read_text(root / "frames" / "case" / "f2.png"), "f2");
  {
    OutputFolder out(root);
    write_file_atomic(out.staging() / "histories" / "b.csv", "b2");
    write_file_atomic(out.staging() / "frames" / "case" / "f1.png", "f1 again");
    write_file_atomic(out.staging() / "envelopes" / "e.csv", "e2");
    out.commit([](const fs::path& folder, const std::string& file) {
      return folder == fs::path("frames") / "case" && file == "f2.png";
    });
  }
  EXPECT_EQ(read_text(root / "histories" / "a.csv"), "a1");  // not rewritten: kept
  EXPECT_EQ(read_text(root / "histories" / "b.csv"), "b2");
  EXPECT_EQ(read_text(root / "frames" / "case" / "f1.png"), "f1 again");
  EXPECT_FALSE(fs::exists(root / "frames" / "case" / "f2.png"));  // stale
  EXPECT_EQ(read_text(root / "envelopes" / "e.csv"), "e2");
  std::vector<std::string> top;
  for (const auto& e : fs::directory_iterator(root)) top.push_back(e.path().filename().string());
  std::sort(top.begin(), top.end());
  EXPECT_EQ(top, (std::vector<std::string>{".vbi-lock", "envelopes", "frames", "histories",
                                           "summary.json"}));
  fs::remove_all(root);
}

}  // namespace
}  // namespace vbi
