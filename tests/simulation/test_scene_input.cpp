// Scene names become paths under --out and CSV column headers: every unusable one is a
// located InputError when the scene is read (issue 17, item 1).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "vbi/core/error.h"
#include "vbi/simulation/run_case.h"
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

// ---------------------------------------------------------------------------
// Unbounded work (issue 17, item 3)

TEST_F(SceneFiles, CrawlingVehicleIsRefusedWithTheEstimateAndTheOverridingKey) {
  // speed_m_s = 1e-6 over 25 m: about 1e9 steps or more; the value sits at line 10, col 13.
  const std::string slow =
      "[[vehicles]]\npreset = \"sprung-mass\"\nspeed_m_s = 1e-6\n[render]\nenabled = false\n";
  std::string e = error_of(kBridge + slow);
  EXPECT_TRUE(has(e, "s.toml:10:13: vehicles[0].speed_m_s: case \"s\" would ")) << e;
  EXPECT_TRUE(has(e, "time steps")) << e;
  EXPECT_TRUE(has(e, "analysis.max_stored_values")) << e;
  // With history rows thinned out, the step count itself is refused (1e-8 m/s: 1.9e11 steps
  // at least).
  std::string slower = slow;
  slower.replace(slower.find("1e-6"), 4, "1e-8");
  e = error_of(kBridge + slower + "[analysis]\noutput_every = 100000\n");
  EXPECT_TRUE(has(e, "DOF-steps")) << e;
  EXPECT_TRUE(has(e, "raise analysis.max_work")) << e;
  // The limits are the user's to raise.
  EXPECT_EQ(error_of(kBridge + slow + "[analysis]\nmax_work = 1e30\nmax_stored_values = 1e30\n"),
            "");
}

TEST_F(SceneFiles, TinyTimeStepIsRefusedAtDtS) {
  std::string e = error_of(kBridge + kVehicle + "[analysis]\ndt_s = 1e-10\n");
  EXPECT_TRUE(has(e, "s.toml:12:8: analysis.dt_s: ")) << e;
}

TEST_F(SceneFiles, StudySpeedOverrideIsCheckedWhereItIsSet) {
  std::string e =
      error_of(kBridge + kVehicle + "[[cases]]\nname = \"a\"\nvehicle_speed_m_s = 1e-7\n");
  EXPECT_TRUE(has(e, "s.toml:13:21: cases[0].vehicle_speed_m_s: ")) << e;
}

TEST_F(SceneFiles, MovingForceIsRefusedOnceTheModesFixTheStep) {
  // A moving force has no frequency of its own, so the scene alone bounds nothing; the
  // modal analysis gives the step, and the case is refused before any step is solved.
  const std::string slow =
      "[[vehicles]]\npreset = \"moving-force\"\nspeed_m_s = 1e-6\n[render]\nenabled = false\n";
  StudySpec s = load_study(write("mf.toml", kBridge + slow));
  try {
    PreparedCase prepared(s.cases.front());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(has(e.what(), "mf.toml:10:13: vehicles[0].speed_m_s: case \"mf\" would hold "))
        << e.what();
  }
}

// ---------------------------------------------------------------------------
// Nonsense that used to run with exit code 0 (issue 17, item 4)

// kBridge with one line replaced; `key` starts the line.
std::string bridge_with(const std::string& key, const std::string& line) {
  std::string b = kBridge;
  auto pos = b.find(key);
  if (pos == std::string::npos) return b + line + "\n";
  b.replace(pos, b.find('\n', pos) - pos, line);
  return b;
}

TEST_F(SceneFiles, NearMechanismAreaIsRejected) {
  std::string e = error_of(bridge_with("elements", "elements = 4\narea_m2 = 1e-300") + kVehicle);
  EXPECT_TRUE(has(e, "s.toml:8:11: bridge.area_m2: ")) << e;
  EXPECT_TRUE(has(e, "radius of gyration")) << e;
}

TEST_F(SceneFiles, ValuesThatOverflowAreLocated) {
  // E_Pa = 1e308 is finite, E I is not.
  std::string e = error_of(bridge_with("E_Pa", "E_Pa = 1e308") + kVehicle);
  EXPECT_TRUE(has(e, "s.toml:4:8: bridge.E_Pa: ")) << e;
  e = error_of(bridge_with("mass_per_length", "mass_per_length_kg_m = 1e308") + kVehicle);
  EXPECT_TRUE(has(e, "bridge.E_Pa: ")) << e;  // the frequency check names E_Pa first
  e = error_of(kBridge + "[[probes]]\nname = \"far\"\nx_m = 1e308\n" + kVehicle);
  EXPECT_TRUE(has(e, "s.toml:10:7: probes[0].x_m: x_m = 1e+308 m is off the deck")) << e;
}

TEST_F(SceneFiles, CrossingInOneStepIsRejected) {
  // 25 m at 100 km/h take 0.9 s (plus the vehicle's length): dt_s = 1 is one step.
  std::string e = error_of(kBridge + kVehicle + "[analysis]\ndt_s = 1\n");
  EXPECT_TRUE(has(e, "s.toml:12:8: analysis.dt_s: dt_s = 1 s cuts the ")) << e;
  EXPECT_EQ(error_of(kBridge + kVehicle + "[analysis]\ndt_s = 0.01\n"), "");
}

TEST_F(SceneFiles, StartPastTheDeckEndIsRejected) {
  std::string e = error_of(kBridge + kVehicle + "start_m = 30.0\n");
  EXPECT_TRUE(has(e,
                  "s.toml:11:11: vehicles[0].start_m: start_m = 30 m puts every tyre past "
                  "the end of the 25 m deck"))
      << e;
}

TEST_F(SceneFiles, NulInAVehicleNameIsRejected) {
  std::string e = error_of(kBridge + kVehicle + "name = \"a\\u0000b\"\n");
  EXPECT_TRUE(has(e, "s.toml:11:8: vehicles[0].name: vehicle name \"a\\x00b\"")) << e;
}

}  // namespace
}  // namespace vbi::simulation
