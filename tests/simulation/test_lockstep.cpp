// The road realisations of a case integrated in lockstep (run_realisations, one
// coupling::VbiGroup) against each realisation run on its own (run_realisation): the same
// numbers, bit for bit, in everything a run records, also when a wheel leaves the road in
// one realisation and not in another (the members' active sets part ways while they share
// the contact geometry).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "case_text.h"
#include "paper_beam.h"
#include "vbi/core/error.h"
#include "vbi/simulation/run_case.h"

namespace vbi::simulation {
namespace {

// 21 modes: one full 16-mode block of the AVX-512 sweep and a 5-mode remainder.
const std::string kCase = test::paper_beam_bridge(30) + R"([analysis]
modes = 21
damping_ratio = 0.02
steps_per_period = 20.0
[[vehicles]]
preset = "VEHICLE"
speed_m_s = 30.0
start_m = -5.0
[road.roughness]
class = "CLASS"
level = "upper"
seed = 1
)";

CaseSpec make_case(const std::string& vehicle, const std::string& road_class) {
  std::string text = kCase;
  text.replace(text.find("VEHICLE"), 7, vehicle);
  text.replace(text.find("CLASS"), 5, road_class);
  return test::parse_case(text);
}

// Every recorded number of two runs, compared exactly (EXPECT_EQ on doubles: bit for bit but
// for the sign of zero, which no output distinguishes).
void expect_identical(const RealisationResult& a, const RealisationResult& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.unsettled_contact_steps, b.unsettled_contact_steps);
  ASSERT_EQ(a.probes.size(), b.probes.size());
  for (const auto& [name, m] : a.probes) {
    const ProbeMaxima& n = b.probes.at(name);
    EXPECT_EQ(m.deflection_min_m, n.deflection_min_m) << name;
    EXPECT_EQ(m.deflection_max_m, n.deflection_max_m) << name;
    EXPECT_EQ(m.velocity_absmax_m_s, n.velocity_absmax_m_s) << name;
    EXPECT_EQ(m.acceleration_absmax_m_s2, n.acceleration_absmax_m_s2) << name;
  }
  ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
  for (std::size_t k = 0; k < a.vehicles.size(); ++k) {
    const auto &x = a.vehicles[k], &y = b.vehicles[k];
    EXPECT_EQ(x.body_vertical_acceleration_absmax_m_s2, y.body_vertical_acceleration_absmax_m_s2);
    ASSERT_EQ(x.events.size(), y.events.size()) << "seed " << a.seed;
    for (std::size_t e = 0; e < x.events.size(); ++e) {
      EXPECT_EQ(x.events[e].tyre, y.events[e].tyre);
      EXPECT_EQ(x.events[e].t_start, y.events[e].t_start);
      EXPECT_EQ(x.events[e].duration, y.events[e].duration);
    }
  }
  EXPECT_EQ(a.history.columns, b.history.columns);
  ASSERT_EQ(a.history.rows.size(), b.history.rows.size());
  for (std::size_t r = 0; r < a.history.rows.size(); ++r)
    ASSERT_EQ(a.history.rows[r], b.history.rows[r]) << "seed " << a.seed << ", row " << r;
  EXPECT_EQ(a.envelope.x_m, b.envelope.x_m);
  EXPECT_EQ(a.envelope.w_min_m, b.envelope.w_min_m);
  EXPECT_EQ(a.envelope.w_max_m, b.envelope.w_max_m);
  EXPECT_EQ(a.envelope.a_absmax_m_s2, b.envelope.a_absmax_m_s2);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    EXPECT_EQ(a.frames[f].t, b.frames[f].t);
    EXPECT_EQ(a.frames[f].bridge, b.frames[f].bridge);
  }
}

TEST(Lockstep, AGroupGivesWhatEachRealisationGivesAloneEvenWhereOnlySomeWheelsLeaveTheRoad) {
  // A two-axle car at 30 m/s on a class C (upper) road: with seeds 1..5 its wheels leave the
  // road in some realisations and not in others (asserted below, so the test keeps testing
  // the parting of the active sets if the road or the car changes).
  CaseSpec spec = make_case("two-axle-car-3d", "C");
  PreparedCase prep(spec);
  const std::vector<unsigned> seeds{1, 2, 3, 4, 5};
  std::vector<RunOptions> options(seeds.size());
  // Every member records everything (histories, envelopes; frames for two of them), and each
  // member's progress callback sees its own steps.
  std::vector<long> last_step(seeds.size(), -1);
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    options[k].frame_rate = k % 2 == 0 ? 25.0 : 0.0;
    options[k].on_step = [&last_step, k](long step) { last_step[k] = step; };
  }
  const std::vector<RealisationResult> group = run_realisations(prep, seeds, options);
  ASSERT_EQ(group.size(), seeds.size());
  int with_losses = 0, without = 0;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    EXPECT_EQ(last_step[k], prep.steps()) << "member " << k << "'s progress";
    RunOptions alone = options[k];
    alone.on_step = {};
    const RealisationResult own = run_realisation(prep, seeds[k], alone);
    expect_identical(own, group[k]);
    int losses = 0;
    for (const auto& v : own.vehicles) losses += v.contact_losses;
    ++(losses > 0 ? with_losses : without);
    EXPECT_FALSE(own.history.rows.empty());
  }
  EXPECT_GE(with_losses, 1) << "no realisation where a wheel leaves the road";
  EXPECT_GE(without, 1) << "no realisation where every wheel stays on the road";
}

TEST(Lockstep, TheFullBridgeAndASingleRealisationRunOnTheirOwn) {
  // Forms that do not share (the full FE bridge) and a group of one give run_realisation's
  // results too.
  CaseSpec spec = make_case("sprung-mass", "D");
  spec.analysis.representation = Representation::kFull;
  PreparedCase full(spec);
  const std::vector<unsigned> seeds{3, 4};
  const std::vector<RunOptions> options(seeds.size());
  const auto group = run_realisations(full, seeds, options);
  for (std::size_t k = 0; k < seeds.size(); ++k)
    expect_identical(run_realisation(full, seeds[k], options[k]), group[k]);
  CaseSpec modal = make_case("sprung-mass", "D");
  PreparedCase one(modal);
  expect_identical(run_realisation(one, 7, RunOptions{}), run_realisations(one, {7}, {{}})[0]);
}

TEST(Lockstep, ADivergingGroupStopsWithStepTimeQuantityAndTheRealisationsSeed) {
  // Linear acceleration is stable only up to omega dt = sqrt(12) (Hughes 9.1.30): at
  // dt = 5 ms the beam's 21st mode (well above 110 Hz) is far beyond it, so every member
  // diverges; the first seed's error is the one reported, as for runs of their own.
  CaseSpec spec = make_case("sprung-mass", "C");
  spec.analysis.newmark = integration::NewmarkParameters::linear_acceleration();
  spec.analysis.dt_s = 5e-3;
  PreparedCase prep(spec);
  ASSERT_GT(2.0 * std::numbers::pi * prep.modes().frequency_hz[prep.modes_used() - 1] * 5e-3,
            std::sqrt(12.0));
  try {
    run_realisations(prep, {4, 5, 6}, std::vector<RunOptions>(3));
    FAIL() << "expected divergence";
  } catch (const DivergenceError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("at step "), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("road seed 4: "), std::string::npos) << msg;
    EXPECT_TRUE(msg.find("displacement of ") != std::string::npos ||
                msg.find("velocity of ") != std::string::npos ||
                msg.find("acceleration of ") != std::string::npos)
        << msg;
  }
}

}  // namespace
}  // namespace vbi::simulation
