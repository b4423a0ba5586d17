// truck_weight_scaling (docs/results-format.md): on a linear bridge under moving forces the
// deflection scales exactly with the weight, so the exponent is 1 and the weight that would
// reach a given "paper" deflection is the linear extrapolation, computed here by hand.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "paper_beam.h"
#include "vbi/simulation/run_case.h"
#include "vbi/simulation/scene_input.h"
#include "vbi/simulation/weight_scaling.h"

namespace vbi::simulation {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(WeightScaling, LinearBridgeScalesExactlyWithWeight) {
  const fs::path dir = fs::temp_directory_path() / "vbi-test-weight-scaling";
  fs::create_directories(dir);
  write(dir / "beam.toml", test::paper_beam_bridge(20) + R"([[vehicles]]
name = "light"
speed_m_s = 20.0
[vehicles.model]
name = "force-100kn"
type = "moving_force"
[[vehicles.model.tyres]]
position_m = [0.0, 0.0]
load_N = 1.0e5
[analysis]
modes = 8
damping_ratio = 0.0
quasi_static = false
[render]
enabled = false
)");
  write(dir / "study.toml", R"(
baseline = "light"
[[cases]]
name = "light"
scene = "beam.toml"
[[cases]]
name = "heavy"
scene = "beam.toml"
[[cases.set.vehicles]]
name = "heavy"
speed_m_s = 20.0
[cases.set.vehicles.model]
name = "force-250kn"
type = "moving_force"
[[cases.set.vehicles.model.tyres]]
position_m = [0.0, 0.0]
load_N = 2.5e5
)");
  StudySpec study = load_study(dir / "study.toml");
  std::vector<CaseOutcome> outcomes;
  for (const auto& c : study.cases) {
    CaseOutcome o;
    o.spec = std::make_shared<CaseSpec>(c);
    o.prepared = std::make_unique<PreparedCase>(*o.spec);
    RunOptions ro;
    ro.record_history = false;
    o.realisations.push_back(run_realisation(*o.prepared, 0, ro));
    outcomes.push_back(std::move(o));
  }
  const double w_light = outcomes[0].realisations[0].probes.at("midspan").deflection_min_m;
  study.paper_values["light"] = {4.0 * w_light, 0.0, 0.0};  // a "paper" 4x the light truck
  const auto j = comparison::truck_weight_scaling(study, outcomes, "midspan");
  ASSERT_TRUE(j.has_value());
  ASSERT_EQ((*j)["rows"].size(), 2u);
  EXPECT_EQ((*j)["rows"][0]["case"], "light");
  EXPECT_NEAR((*j)["rows"][1]["weight_kN"].get<double>(), 250.0, 1e-9);
  const double w_heavy = (*j)["rows"][1]["deflection_min_m"].get<double>();
  EXPECT_NEAR(w_heavy / w_light, 2.5, 1e-9);  // linear bridge, same steps
  const std::string s = (*j)["explanation"];
  // Linear extrapolation: 4 x 100 kN from either run; the heavy run closes (2.5 - 1) / (4 - 1).
  EXPECT_NE(s.find("weight^1.00"), std::string::npos) << s;
  EXPECT_NE(s.find("needs a truck of 400 kN"), std::string::npos) << s;
  EXPECT_NE(s.find("closes 50 %"), std::string::npos) << s;
  // The rest: 4 - 2.5 = 1.5 light-truck deflections, 37.5 % of the "paper", 60 % more weight.
  EXPECT_NE(s.find("(38 % of the paper's value) would take a truck 60 % heavier than the 250 kN"),
            std::string::npos)
      << s;
  // Both are moving forces of different weight: nothing but weight differs.
  EXPECT_EQ(s.find("differ in more than weight"), std::string::npos) << s;
  // One weight only: no scaling.
  outcomes.pop_back();
  EXPECT_FALSE(comparison::truck_weight_scaling(study, outcomes, "midspan").has_value());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vbi::simulation
