#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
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

}  // namespace
}  // namespace vbi
