// Properties of the coupled solver that hold whatever the bridge: linearity across
// vehicles, symmetry of direction, and unilateral contact (a wheel in the air
// carries nothing and its body falls freely).
#include <gtest/gtest.h>

#include <cmath>

#include "case_text.h"
#include "paper_beam.h"
#include "vbi/simulation/run_case.h"

namespace vbi::simulation {
namespace {

const std::string kBeam = test::paper_beam_bridge(30) + R"([analysis]
modes = 16
damping_ratio = 0.0
steps_per_period = 30.0
)";

using test::parse_case;

RealisationResult run(const CaseSpec& spec) {
  PreparedCase prep(spec);
  return run_realisation(prep, prep.base_seed(), RunOptions{});
}

std::vector<double> midspan(const RealisationResult& r) {
  std::vector<double> w;
  for (const auto& row : r.history.rows) w.push_back(row[1]);
  return w;
}

TEST(CoupledSystem, TwoMovingForcesSuperposeExactly) {
  // A linear bridge under two constant forces is the sum of the two alone (same steps).
  const std::string f1 =
      "[[vehicles]]\nname = \"a\"\npreset = \"moving-force\"\nspeed_m_s = 20.0\nstart_m = 0.0\n";
  const std::string f2 =
      "[[vehicles]]\nname = \"b\"\npreset = \"moving-force\"\nspeed_m_s = 20.0\nstart_m = -7.0\n";
  // Both runs must last equally long: the later force sets the end, so keep it in all three.
  auto both = run(parse_case(kBeam + f1 + f2));
  auto only_a = parse_case(kBeam + f1 + f2);
  only_a.vehicles[1].model.constant_load = {0.0};
  auto only_b = parse_case(kBeam + f1 + f2);
  only_b.vehicles[0].model.constant_load = {0.0};
  auto wa = midspan(run(only_a)), wb = midspan(run(only_b)), wab = midspan(both);
  ASSERT_EQ(wa.size(), wab.size());
  double peak = 0;
  for (double w : wab) peak = std::max(peak, std::abs(w));
  for (std::size_t i = 0; i < wab.size(); ++i)
    EXPECT_NEAR(wab[i], wa[i] + wb[i], 1e-9 * peak) << "row " << i;
}

TEST(CoupledSystem, TravelDirectionDoesNotMatterOnASymmetricBeam) {
  const std::string v = "[[vehicles]]\npreset = \"sprung-mass\"\nspeed_m_s = 25.0\nstart_m = 0.0\n";
  auto plus = run(parse_case(kBeam + v + "direction = \"+x\"\n"));
  auto minus = run(parse_case(kBeam + v + "direction = \"-x\"\n"));
  const auto &p = plus.probes.at("midspan"), &m = minus.probes.at("midspan");
  EXPECT_NEAR(m.deflection_min_m / p.deflection_min_m, 1.0, 1e-6);
  EXPECT_NEAR(m.acceleration_absmax_m_s2 / p.acceleration_absmax_m_s2, 1.0, 1e-6);
}

TEST(CoupledSystem, AWheelThrownByAStepFliesFreelyAndLandsAgain) {
  // A 5 cm step on the approach throws the sprung mass: while airborne the tyre carries
  // nothing and the body accelerates at -g; it must land again before the deck.
  const std::string v = R"(
[[vehicles]]
preset = "sprung-mass"
speed_m_s = 25.0
start_m = -30.0
[road]
[[road.features]]
shape = "step"
station_m = -29.0
height_m = 0.05
[road.roughness]
class = "A"
level = "lower"
seed = 3
)";
  CaseSpec c = parse_case(kBeam + v);
  PreparedCase prep(c);
  RunOptions o;
  auto r = run_realisation(prep, prep.base_seed(), o);
  const auto& veh = r.vehicles.at(0);
  ASSERT_GE(veh.contact_losses, 1);
  // start_m = -30 at 25 m/s: the tyre reaches the deck at t = 1.2 s. The first flight
  // (off the step) ends before then; later, smaller hops may follow on the deck, but every
  // flight ends (duration > 0, not -1 for still airborne at the end).
  const double t_deck = 30.0 / 25.0;
  const auto& first = veh.events.front();
  EXPECT_GT(first.t_start, 1.0 / 25.0 - 1e-9) << "not before the step at 1 m";
  EXPECT_GT(first.duration, 0.0);
  EXPECT_LT(first.t_start + first.duration, t_deck) << "the thrown wheel landed on the deck";
  for (const auto& e : veh.events)
    EXPECT_GT(e.duration, 0.0) << "flight from t = " << e.t_start << " s never ended";
  // Columns: t, w, v, a, body_z, body_a, tyre force.
  bool saw_flight = false;
  for (const auto& row : r.history.rows) {
    EXPECT_GE(row[6], 0.0) << "a tyre never pulls (t = " << row[0] << ")";
    if (row[6] == 0.0) {
      saw_flight = true;
      EXPECT_NEAR(row[5], -9.81, 1e-6) << "free fall at t = " << row[0];
    }
  }
  EXPECT_TRUE(saw_flight);
}

}  // namespace
}  // namespace vbi::simulation
