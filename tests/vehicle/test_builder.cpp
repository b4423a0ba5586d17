// The truck builder (vbi/vehicle/builder.h): the built 12-DOF truck's eigenfrequencies,
// computed here from its assembled M and K, equal the targets; its static axle loads
// (solved by assemble() on a rigid road) equal the inputs.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "vbi/core/error.h"
#include "vbi/vehicle/builder.h"

namespace vbi::vehicle {
namespace {

TruckTargets jtj_300kn() {
  // JTJ 021-89, 汽车-20级 heavy truck: 60 + 120 + 120 kN at 4.0 + 1.4 m, track 1.8 m.
  TruckTargets t;
  t.axle_load_N = {60e3, 120e3, 120e3};
  t.axle_spacing_m = {4.0, 1.4};
  t.track_m = 1.8;
  t.cg_height_m = 1.8;
  t.unsprung_mass_kg = {800, 1200, 1200};
  t.bounce_hz = 1.8;
  t.pitch_hz = 2.0;
  t.front_hop_hz = 10.0;
  t.rear_hop_hz = 12.0;
  t.body_damping_ratio = 0.12;
  t.axle_damping_ratio = 0.10;
  return t;
}

TEST(TruckBuilder, FrequenciesFromMAndKMatchTheTargets) {
  const TruckTargets t = jtj_300kn();
  const VehicleModel vm = build_three_axle_truck(t);
  const AssembledVehicle av = assemble(vm);
  ASSERT_EQ(av.size(), 12);
  // Independent of the builder's own mode picking: all 12 eigenfrequencies, then the targets
  // must each be one of them.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(av.K, av.M);
  ASSERT_EQ(es.info(), Eigen::Success);
  std::vector<double> f;
  for (int i = 0; i < 12; ++i)
    f.push_back(std::sqrt(es.eigenvalues()[i]) / (2.0 * std::numbers::pi));
  for (double target : {t.bounce_hz, t.pitch_hz, t.front_hop_hz, t.rear_hop_hz}) {
    double nearest = 1e9;
    for (double x : f) nearest = std::abs(x - target) < std::abs(nearest - target) ? x : nearest;
    EXPECT_NEAR(nearest / target, 1.0, 1e-6) << target << " Hz";
  }
  const auto picked = truck_vertical_frequencies_hz(vm, av);
  EXPECT_NEAR(picked[0], 1.8, 1e-6);
  EXPECT_NEAR(picked[1], 2.0, 1e-6);
  EXPECT_NEAR(picked[2], 10.0, 1e-6);
  EXPECT_NEAR(picked[3], 12.0, 1e-6);
  ::testing::Test::RecordProperty("frequencies_hz", fmt::format("{:.3f}", fmt::join(f, " ")));
}

TEST(TruckBuilder, StaticAxleLoadsAreTheInputs) {
  const VehicleModel vm = build_three_axle_truck(jtj_300kn());
  const AssembledVehicle av = assemble(vm);
  ASSERT_EQ(av.static_load.size(), 6u);  // left and right per axle
  const double want[3] = {60e3, 120e3, 120e3};
  for (int axle = 0; axle < 3; ++axle)
    EXPECT_NEAR(av.static_load[2 * axle] + av.static_load[2 * axle + 1], want[axle], 1e-6 * 300e3)
        << "axle " << axle + 1;
  double mass = 0;
  for (const auto& b : vm.bodies) mass += b.mass;
  EXPECT_NEAR(mass * kGravity, 300e3, 1e-6);
}

TEST(TruckBuilder, UnequalTandemLoadsAndBadTargetsAreHandled) {
  TruckTargets t = jtj_300kn();
  t.axle_load_N = {60e3, 130e3, 110e3};
  const AssembledVehicle av = assemble(build_three_axle_truck(t));
  EXPECT_NEAR(av.static_load[2] + av.static_load[3], 130e3, 1e-3);
  EXPECT_NEAR(av.static_load[4] + av.static_load[5], 110e3, 1e-3);
  t = jtj_300kn();
  t.rear_hop_hz = 3.0;  // below what the tandem's ride rate allows
  EXPECT_THROW(build_three_axle_truck(t), InputError);
  t = jtj_300kn();
  t.unsprung_mass_kg = {7000, 1200, 1200};
  EXPECT_THROW(build_three_axle_truck(t), InputError);
}

}  // namespace
}  // namespace vbi::vehicle
