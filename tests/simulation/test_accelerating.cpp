// Vehicles that accelerate (issue 12): the accelerating damped sprung mass over a ramp
// against the independent modal-series RK4 reference with x(t) = v0 t + a t^2 / 2
// (reference.h), and the run's end time following the motion law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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
  std::printf("midspan w: vbi %.6e m, reference %.6e m (%+.3f %%)\n", w, ref.w_mid_min,
              100.0 * (w / ref.w_mid_min - 1.0));
  std::printf("sprung-mass |a|max: vbi %.6f, reference %.6f m/s^2 (%+.3f %%)\n", acc,
              ref.body_acc_absmax, 100.0 * (acc / ref.body_acc_absmax - 1.0));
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

}  // namespace
}  // namespace vbi::simulation
