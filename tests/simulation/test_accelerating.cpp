// Vehicles that accelerate (issue 12): the accelerating damped sprung mass over a ramp
// against the independent modal-series RK4 reference with x(t) = v0 t + a t^2 / 2
// (reference.h), and the run's end time following the motion law.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "reference.h"
#include "vbi/simulation/run_case.h"
#include "vbi/simulation/scene_input.h"

namespace vbi::simulation {
namespace {

const std::string kScene =
    std::string(VBI_TEST_SOURCE_DIR) + "/scenes/verification/accelerating-sprung-mass.toml";

constexpr double kL = 25.0, kV0 = 25.0, kA = 10.0;

testing::ReferenceResult reference(bool deck_slope_in_damper) {
  testing::ReferenceBeam beam{kL, 3.5e10 * 1.3901, 18358.0, 40};
  testing::ReferenceVehicle veh{5750.0, 0.0, {{0.0, 0.0, 1595e3, 4e5}}};
  const double x1 = kL / 3.0, x2 = kL / 2.0, h = 0.01;
  testing::ReferenceMotion m;
  m.v0 = kV0;
  m.a = kA;
  m.road = [=](double x) { return x <= x1 ? 0.0 : x >= x2 ? h : h * (x - x1) / (x2 - x1); };
  m.road_slope = [=](double x) { return x > x1 && x < x2 ? h / (x2 - x1) : 0.0; };
  m.deck_slope_in_damper = deck_slope_in_damper;
  return testing::modal_series_reference(beam, veh, m, 1e-5);
}

TEST(Accelerating, SprungMassOverRampMatchesModalSeriesWithinHalfPercent) {
  StudySpec study = load_study(kScene);
  PreparedCase prep(study.cases.at(0));
  // The run ends when the mass leaves the beam: 25 t + 5 t^2 = 25 m.
  const double t_exit = (-kV0 + std::sqrt(kV0 * kV0 + 2.0 * kA * kL)) / kA;
  EXPECT_NEAR(prep.end_time_s(), t_exit, prep.dt_s());
  RunOptions o;
  o.record_history = false;
  RealisationResult r = run_realisation(prep, prep.base_seed(), o);
  const auto ref = reference(true);
  const double w = r.probes.at("midspan").deflection_min_m;
  const double acc = r.vehicles.at(0).body_vertical_acceleration_absmax_m_s2;
  RecordProperty("w_vbi_minus_reference_pct",
                 fmt::format("{:+.3f}", 100.0 * (w / ref.w_mid_min - 1.0)));
  RecordProperty("acc_vbi_minus_reference_pct",
                 fmt::format("{:+.3f}", 100.0 * (acc / ref.body_acc_absmax - 1.0)));
  EXPECT_NEAR(w / ref.w_mid_min, 1.0, 0.005) << w << " vs " << ref.w_mid_min;
  EXPECT_NEAR(acc / ref.body_acc_absmax, 1.0, 0.005) << acc << " vs " << ref.body_acc_absmax;
  EXPECT_EQ(r.vehicles.at(0).contact_losses, 0);
}

TEST(Accelerating, ConstantSpeedDiffersFromTheAcceleratingRunByFarMoreThanTheTolerance) {
  // A solver that ignored acceleration_m_s2 would fail the 0.5 % test above: the same vehicle
  // at a constant 25 m/s has a sprung-mass peak 15 % lower (reference against reference).
  testing::ReferenceBeam beam{kL, 3.5e10 * 1.3901, 18358.0, 40};
  testing::ReferenceVehicle veh{5750.0, 0.0, {{0.0, 0.0, 1595e3, 4e5}}};
  auto with_ramp = [](testing::ReferenceMotion m) {
    const double x1 = kL / 3.0, x2 = kL / 2.0, h = 0.01;
    m.road = [=](double x) { return x <= x1 ? 0.0 : x >= x2 ? h : h * (x - x1) / (x2 - x1); };
    m.road_slope = [=](double x) { return x > x1 && x < x2 ? h / (x2 - x1) : 0.0; };
    return m;
  };
  const auto still =
      testing::modal_series_reference(beam, veh, with_ramp({kV0, 0.0, {}, {}, true}), 1e-5);
  const auto fast = reference(true);
  EXPECT_GT(fast.body_acc_absmax / still.body_acc_absmax, 1.1);
}

// The deck-slope (convective) term of the tyre damper (issue 12 item 2): the rate of the deck
// height under a moving wheel is d/dt w(x(t), t) = w_t + x' w_x. With the large 4e5 N s/m damper
// of the verification vehicle at a constant 25 m/s on a smooth road, leaving out x' w_x moves the
// sprung-mass acceleration peak by -2.59 %, so the 0.5 % check against the reference
// with the term detects it. Both bridge forms carry the term. Issue 12 said "about 6 %": the
// change is that of the peak of a small signal (0.035 m/s^2 on the smooth road), and it
// depends on the motion: by the same reference, at constant 10 / 25 / 40 m/s it is +0.44 /
// -2.59 / +1.54 %, accelerating at 10 m/s^2 from those speeds -5.07 / -8.94 / -8.88 %, and
// over the 10 mm ramp, where the road dominates, at most 0.16 % (docs/vehicle-motion.md).
testing::ReferenceResult smooth_reference(bool deck_slope_in_damper) {
  testing::ReferenceBeam beam{kL, 3.5e10 * 1.3901, 18358.0, 40};
  testing::ReferenceVehicle veh{5750.0, 0.0, {{0.0, 0.0, 1595e3, 4e5}}};
  return testing::modal_series_reference(beam, veh, {kV0, 0.0, {}, {}, deck_slope_in_damper}, 1e-5);
}

RealisationResult smooth_run(Representation form) {
  StudySpec study = load_study(kScene);
  CaseSpec spec = study.cases.at(0);
  spec.vehicles.at(0).acceleration_m_s2 = 0.0;  // constant 25 m/s
  spec.road.features.clear();                   // smooth road
  spec.analysis.representation = form;
  PreparedCase prep(spec);
  RunOptions o;
  o.record_history = false;
  return run_realisation(prep, prep.base_seed(), o);
}

TEST(DeckSlopeInTyreDamper, ReferenceWithoutTheTermDiffersBySeveralPercent) {
  const auto with = smooth_reference(true), without = smooth_reference(false);
  const double change = without.body_acc_absmax / with.body_acc_absmax - 1.0;
  RecordProperty("without_minus_with_pct", fmt::format("{:+.3f}", 100.0 * change));
  // -2.59 % measured: several times the 0.5 % tolerance of the next tests, so they fail
  // without the term.
  EXPECT_GT(std::abs(change), 0.02);
}

void expect_matches_reference_with_term(Representation form, const char* name) {
  const RealisationResult r = smooth_run(form);
  const auto ref = smooth_reference(true);
  const double w = r.probes.at("midspan").deflection_min_m;
  const double acc = r.vehicles.at(0).body_vertical_acceleration_absmax_m_s2;
  ::testing::Test::RecordProperty(fmt::format("{}_w_vbi_minus_reference_pct", name),
                                  fmt::format("{:+.3f}", 100.0 * (w / ref.w_mid_min - 1.0)));
  ::testing::Test::RecordProperty(
      fmt::format("{}_acc_vbi_minus_reference_pct", name),
      fmt::format("{:+.3f}", 100.0 * (acc / ref.body_acc_absmax - 1.0)));
  EXPECT_NEAR(w / ref.w_mid_min, 1.0, 0.005) << w << " vs " << ref.w_mid_min;
  EXPECT_NEAR(acc / ref.body_acc_absmax, 1.0, 0.005) << acc << " vs " << ref.body_acc_absmax;
  EXPECT_EQ(r.vehicles.at(0).contact_losses, 0);
}

TEST(DeckSlopeInTyreDamper, ModalFormMatchesReferenceWithTheTermWithinHalfPercent) {
  expect_matches_reference_with_term(Representation::kModal, "modal");
}

TEST(DeckSlopeInTyreDamper, FullFormMatchesReferenceWithTheTermWithinHalfPercent) {
  expect_matches_reference_with_term(Representation::kFull, "full");
}

TEST(DeckSlopeInTyreDamper, ModalAndFullFormsAgree) {
  const RealisationResult m = smooth_run(Representation::kModal);
  const RealisationResult f = smooth_run(Representation::kFull);
  const double am = m.vehicles.at(0).body_vertical_acceleration_absmax_m_s2;
  const double af = f.vehicles.at(0).body_vertical_acceleration_absmax_m_s2;
  RecordProperty("full_minus_modal_pct", fmt::format("{:+.3f}", 100.0 * (af / am - 1.0)));
  EXPECT_NEAR(af / am, 1.0, 0.005);
  EXPECT_NEAR(f.probes.at("midspan").deflection_min_m / m.probes.at("midspan").deflection_min_m,
              1.0, 0.005);
}

}  // namespace
}  // namespace vbi::simulation
