// Scene names become paths under --out and CSV column headers: every unusable one is a
// located InputError when the scene is read (issue 17, item 1).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "vbi/core/error.h"
#include "vbi/simulation/scene_input.h"

namespace vbi::simulation {
namespace {

namespace fs = std::filesystem;

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "vbi-scene-input-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // The InputError message of loading `text` as NAME, or "" when it loads.
  std::string error_of(const std::string& text, const std::string& name = "s.toml") {
    try {
      load_study(write(name, text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

// The Yang & Yau beam (scenes/verification/yang-yau-sprung-mass.toml), coarse.
const std::string kBridge =
    "[bridge]\ntype = \"simple-beam\"\nlength_m = 25.0\nE_Pa = 2.87e9\nI_m4 = 2.9\n"
    "mass_per_length_kg_m = 2303.0\nelements = 4\n";
const std::string kVehicle = "[[vehicles]]\npreset = \"sprung-mass\"\nspeed_km_h = 100.0\n";

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(SceneFiles, SceneNameThatIsNotAFileNameIsRejectedWithItsLocation) {
  // Each value sits on line 1, column 8 (after `name = `).
  for (const std::string value :
       {"\"/tmp/victim\"", "\"..\"", "\".\"", "\"\"", "\"a/b\"", "\"a\\\\b\"", "\"-rf\"",
        "\"a\\u0000b\"", "\"a\\tb\"", "\"a\\nb\"", "\".hidden\""}) {
    std::string e = error_of("name = " + value + "\n" + kBridge + kVehicle);
    EXPECT_TRUE(has(e, "s.toml:1:8: name: ")) << value << " -> " << e;
  }
  // A long name is refused too (file systems stop at 255 bytes).
  EXPECT_TRUE(has(error_of("name = \"" + std::string(201, 'x') + "\"\n" + kBridge + kVehicle),
                  "at most 200"));
  EXPECT_EQ(error_of("name = \"my run 2\"\n" + kBridge + kVehicle), "");
}

TEST_F(SceneFiles, SceneFileNameThatCannotNameTheOutputsIsRejected) {
  // Without `name` the case is named after the file; "-x.toml" would start with '-'.
  std::string e = error_of(kBridge + kVehicle, "-x.toml");
  EXPECT_TRUE(has(e, "the scene file's name \"-x\"")) << e;
}

TEST_F(SceneFiles, StudyCaseNamesDotAndDotDotAreRejected) {
  for (const std::string n : {"..", ".", ".a", "-a"}) {
    std::string e = error_of(kBridge + kVehicle + "[[cases]]\nname = \"" + n + "\"\n");
    // [[cases]] is on line 11; `name = "` puts the value at column 8 of line 12.
    EXPECT_TRUE(has(e, "s.toml:12:8: cases[0].name: ")) << n << " -> " << e;
  }
}

TEST_F(SceneFiles, StudyCaseNamesThatShareAnOutputFileAreRejected) {
  std::string e =
      error_of(kBridge + kVehicle + "[[cases]]\nname = \"a\"\n[[cases]]\nname = \"a-psd\"\n");
  EXPECT_TRUE(has(e, "cases[1].name: cases \"a\" and \"a-psd\" would both write road/a-psd.csv"))
      << e;
  e = error_of(kBridge + kVehicle + "[[cases]]\nname = \"side-by-side\"\n");
  EXPECT_TRUE(has(e, "cases[0].name: \"side-by-side\" is reserved")) << e;
}

TEST_F(SceneFiles, CsvHeaderNamesRejectCommaQuoteAndLineBreak) {
  std::string e = error_of(kBridge + "[[probes]]\nname = \"a,b\"\nx_m = 1.0\n" + kVehicle);
  EXPECT_TRUE(has(e, "s.toml:9:8: probes[0].name: ")) << e;
  EXPECT_TRUE(has(e, "CSV column header")) << e;
  e = error_of(kBridge + kVehicle + "name = \"say \\\"hi\\\"\"\n");
  EXPECT_TRUE(has(e, "s.toml:11:8: vehicles[0].name: ")) << e;
  e = error_of(kBridge + kVehicle + "name = \"two\\nlines\"\n");
  EXPECT_TRUE(has(e, "vehicles[0].name: ")) << e;
  EXPECT_TRUE(has(e, "two\\x0alines")) << e;  // shown on one line
}

TEST_F(SceneFiles, TyreNameWithACommaIsRejected) {
  const std::string vehicle =
      "[[vehicles]]\nspeed_m_s = 10.0\n[vehicles.model]\nname = \"m\"\n"
      "[[vehicles.model.bodies]]\nname = \"b\"\nmass_kg = 1000.0\ncentre_m = [0.0, 0.0, 1.0]\n"
      "dofs = [\"vertical\"]\n[[vehicles.model.tyres]]\nname = \"x,y\"\nbody = \"b\"\n"
      "position_m = [0.0, 0.0]\nkz_N_m = 1.0e5\n";
  std::string e = error_of(kBridge + vehicle);
  EXPECT_TRUE(has(e, "s.toml:18:8: vehicles[0].model.tyres[0].name: ")) << e;
}

}  // namespace
}  // namespace vbi::simulation
