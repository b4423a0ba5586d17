// Inputs found by fuzz/fuzz_scene, minimised. Each must be read or rejected with a
// vbi::InputError naming where; a crash, a sanitizer report or any other exception
// was the bug. The reading mirrors the harness: every key through the Table
// accessors, then read_case for a small simple beam.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "vbi/core/error.h"
#include "vbi/scene/document.h"
#include "vbi/simulation/scene_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace vbi::scene {
namespace {

// Parses `text` as the harness does; returns the InputError message or "" when read.
std::string read_like_the_fuzzer(const std::string& text) {
  try {
    auto doc = Document::parse(text, "fuzz.toml");
    Table root = doc->root();
    if (root.has("bridge")) simulation::read_case(doc->root(), "fuzz");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// toml++ gives no double for an integer literal beyond 2^53; the reader dereferenced
// the empty optional. Such a literal is a number, rounded to the nearest double.
TEST(SceneFuzzRegression, IntegerBeyondTwoToThe53IsANumber) {
  auto doc =
      Document::parse("length_m = 9007199254740993\nf = [1, 9007199254740993]\n", "big.toml");
  Table t = doc->root();
  EXPECT_EQ(t.number("length_m", Range::positive("m")), 9007199254740992.0);
  auto f = t.numbers("f", Range::positive(""));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[1], 9007199254740992.0);
  // And a range check still applies to it.
  auto doc2 = Document::parse("ratio = -9007199254740993\n", "big.toml");
  try {
    doc2->root().number("ratio", Range::closed(0.0, 1.0, ""));
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("big.toml:1:9: ratio: expected a number in [0, 1]"),
              std::string::npos)
        << e.what();
  }
}

TEST(SceneFuzzRegression, CaseWithAHugeIntegerLengthIsRead) {
  // The verification beam (scenes/verification/yang-yau-sprung-mass.toml) with a length
  // literal that has no exact double.
  const std::string scene =
      "[bridge]\ntype = \"simple-beam\"\nlength_m = 9007199254740993\nE_Pa = 2.87e9\n"
      "I_m4 = 2.9\nmass_per_length_kg_m = 2303.0\nelements = 4\n"
      "[[vehicles]]\npreset = \"sprung-mass\"\nspeed_km_h = 100.0\n";
  // The literal is read; a 9e15 m span is then refused by the beam's cross-checks, with
  // its location, rather than crashing the reader.
  EXPECT_EQ(read_like_the_fuzzer(scene).rfind("fuzz.toml:5:8: bridge.I_m4: ", 0), 0u);
}

// Debian's toml++ 3.3.0 recursed once per dotted-key segment and overflowed the stack on
// 80 KB of `a.a.a...` (exit 139). Depth is measured before the text reaches it.
std::string repeated(const std::string& unit, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += unit;
  return s;
}

void expect_too_deep(const std::string& text, const std::string& where) {
  std::string e = read_like_the_fuzzer(text);
  EXPECT_NE(e.find(where), std::string::npos) << e.substr(0, 200);
  EXPECT_NE(e.find("nest deeper than 64 levels"), std::string::npos) << e.substr(0, 200);
}

TEST(SceneFuzzRegression, DeepDottedKeyIsAnInputErrorNotACrash) {
  // python3 -c "print('a'+'.a'*39999+' = 1')": the 64th dot is at column 128.
  expect_too_deep("a" + repeated(".a", 39999) + " = 1\n", "fuzz.toml:1:128: ");
  expect_too_deep("[" + repeated("a.", 40000) + "a]\nx = 1\n", "fuzz.toml:1:");
  expect_too_deep("x = {" + repeated("a.", 40000) + "a = 1}\n", "fuzz.toml:1:");
  // Dotted keys under a deep header add up.
  expect_too_deep("[" + repeated("a.", 40) + "a]\n" + repeated("b.", 30) + "b = 1\n",
                  "fuzz.toml:2:");
}

TEST(SceneFuzzRegression, DeepArraysAndInlineTablesAreInputErrors) {
  expect_too_deep("a = " + repeated("[", 100000) + "\n", "fuzz.toml:1:");
  expect_too_deep("a = " + repeated("{b = ", 20000) + "1" + repeated("}", 20000) + "\n",
                  "fuzz.toml:1:");
  // Across lines inside an array.
  expect_too_deep("a = [\n" + repeated("[\n", 100) + "1" + repeated("]", 101) + "\n", "fuzz.toml:");
}

TEST(SceneFuzzRegression, DepthCountsOnlyStructureNotStringsOrComments) {
  // Brackets, braces and dots inside strings and comments are text, not nesting.
  const std::string text = "s = \"" + repeated("[{.", 1000) + "\"\nt = '''\n" +
                           repeated("[[", 1000) + "'''\n# " + repeated("[.", 1000) + "\n" + "\"" +
                           repeated("q.", 100) + "\".b = 1\n" + "a" + repeated(".a", 55) +
                           " = [[1], {x = [2]}]\n";
  auto doc = Document::parse(text, "ok.toml");
  EXPECT_TRUE(doc->root().has("s"));
  EXPECT_TRUE(doc->root().has("a"));
}

TEST(SceneFuzzRegression, OversizedSceneIsAnInputError) {
  std::string text = "# " + std::string(16u << 20, 'x') + "\n";
  std::string e = read_like_the_fuzzer(text);
  EXPECT_NE(e.find("at most 16 MiB"), std::string::npos) << e.substr(0, 200);
}

TEST(SceneFuzzRegression, ExtendsChainIsBoundedAsAWhole) {
  // 9 MiB + 9 MiB: each file alone is allowed, together they are not.
  const std::string pad = "# " + std::string(9u << 20, 'x') + "\n";
  std::map<std::string, std::string> files{{"/m/a.toml", "extends = \"b.toml\"\n" + pad},
                                           {"/m/b.toml", pad + "x = 1\n"}};
  FileSource source = [&](const std::filesystem::path& p,
                          std::size_t max_bytes) -> std::optional<std::string> {
    auto it = files.find(p.lexically_normal().string());
    if (it == files.end()) return std::nullopt;
    return it->second.substr(0, max_bytes + 1);
  };
  try {
    Document::load("/m/a.toml", source);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    // Reported where the base is named.
    EXPECT_NE(std::string(e.what()).find("/m/a.toml:1:11: extends: "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("at most 16 MiB"), std::string::npos) << e.what();
  }
  files["/m/b.toml"] = "x = 1\n";
  EXPECT_EQ(Document::load("/m/a.toml", source)->root().number("x", Range{}), 1.0);
}

// Every checked-in corpus input through the fuzz harness (fuzz/fuzz_scene.cpp), which
// returns normally for anything read or rejected with an InputError.
TEST(SceneFuzzRegression, CorpusRunsThroughTheHarness) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(VBI_FUZZ_CORPUS)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
    ++n;
  }
  EXPECT_GE(n, 20u);
}

}  // namespace
}  // namespace vbi::scene
