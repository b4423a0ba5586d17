// The motion law (vbi/vehicle/motion.h) against the closed forms of constant acceleration,
// and the longitudinal load transfer of a rigid two-axle body against statics.
#include <gtest/gtest.h>

#include <cmath>

#include "vbi/vehicle/motion.h"
#include "vbi/vehicle/vehicle.h"

namespace vbi::vehicle {
namespace {

TEST(Motion, ConstantAccelerationIsTheClosedForm) {
  const Motion m = Motion::constant_acceleration(25.0, 10.0);
  for (double t : {0.0, 0.3, 0.7, 2.0}) {
    EXPECT_NEAR(m.distance(t), 25.0 * t + 5.0 * t * t, 1e-12);
    EXPECT_NEAR(m.speed(t), 25.0 + 10.0 * t, 1e-12);
    EXPECT_EQ(m.acceleration(t), 10.0);
    EXPECT_NEAR(m.time_at(m.distance(t)), t, 1e-12);
  }
  EXPECT_TRUE(std::isinf(m.stop_time()));
}

TEST(Motion, BrakingStopsAtZeroSpeedAndStays) {
  // 60 km/h braking at 4 m/s^2: stops after v0 / a = 4.17 s and v0^2 / (2 a) = 34.7 m.
  const double v0 = 60.0 / 3.6, a = -4.0;
  const Motion m = Motion::constant_acceleration(v0, a);
  const double ts = v0 / 4.0, s_stop = v0 * v0 / 8.0;
  EXPECT_NEAR(m.stop_time(), ts, 1e-12);
  EXPECT_NEAR(m.distance(ts), s_stop, 1e-9);
  EXPECT_NEAR(m.distance(ts + 10.0), s_stop, 1e-9);
  EXPECT_EQ(m.speed(ts + 1.0), 0.0);
  EXPECT_EQ(m.acceleration(ts + 1.0), 0.0);
  EXPECT_EQ(m.acceleration(0.5 * ts), a);
  EXPECT_NEAR(m.time_at(0.5 * s_stop), ts * (1.0 - std::sqrt(0.5)), 1e-9);
  EXPECT_TRUE(std::isinf(m.time_at(s_stop + 0.01)));
}

TEST(Motion, ProfileIsConstantAccelerationBetweenStations) {
  // v^2 linear in distance: at the middle of [0, 100] m from 20 to 10 m/s, v^2 = (400 + 100) / 2.
  const Motion m = Motion::profile({-50.0, 0.0, 100.0, 150.0}, {20.0, 20.0, 10.0, 0.0});
  EXPECT_NEAR(m.speed(0.0), 20.0, 1e-12);
  const double t_mid = m.time_at(50.0);
  EXPECT_NEAR(m.speed(t_mid), std::sqrt(250.0), 1e-9);
  // Time over [0, 100]: 2 ds / (v1 + v2); then 10 -> 0 m/s over 50 m takes 10 s.
  EXPECT_NEAR(m.time_at(100.0), 200.0 / 30.0, 1e-9);
  EXPECT_NEAR(m.acceleration(1.0), (100.0 - 400.0) / 200.0, 1e-12);
  EXPECT_NEAR(m.stop_time(), 200.0 / 30.0 + 10.0, 1e-9);
  EXPECT_NEAR(m.distance(1e3), 150.0, 1e-9);
  // Starting inside an interval: the speed there is the v^2 interpolation.
  const Motion inside = Motion::profile({-100.0, 100.0}, {30.0, 10.0});
  EXPECT_NEAR(inside.speed(0.0), std::sqrt(500.0), 1e-9);
  EXPECT_THROW(Motion::profile({0.0, 10.0}, {0.0, 10.0}), std::invalid_argument);
  EXPECT_THROW(Motion::profile({0.0, 0.0}, {5.0, 10.0}), std::invalid_argument);
}

TEST(LoadTransfer, RigidTwoAxleBodyShiftsMhOverWheelbase) {
  // Body m = 10 t, centre of gravity h = 1.5 m high midway between axles l = 5 m apart.
  // Statics (e.g. T.D. Gillespie, Fundamentals of Vehicle Dynamics, SAE 1992, ch. 2, axle loads
  // under acceleration on level ground): under a forward acceleration a the front axle loses m a h
  // / l, the rear gains it.
  VehicleModel vm;
  vm.bodies.push_back({"body",
                       1e4,
                       0,
                       3e4,
                       0,
                       Eigen::Vector3d(-2.5, 0, 1.5),
                       {1, 1, 1},
                       {BodyDof::kVertical, BodyDof::kPitch}});
  vm.tyres.push_back({"front", 0, Eigen::Vector3d(0, 0, 0), 1e6, 0, 0, 0});
  vm.tyres.push_back({"rear", 0, Eigen::Vector3d(-5, 0, 0), 2e6, 0, 0, 0});
  const AssembledVehicle av = assemble(vm);
  ASSERT_EQ(av.load_transfer.size(), 2u);
  EXPECT_NEAR(av.load_transfer[0], -1e4 * 1.5 / 5.0, 1e-6);
  EXPECT_NEAR(av.load_transfer[1], 1e4 * 1.5 / 5.0, 1e-6);
  // The couple is -m h on the pitch DOF (positive pitch lowers the nose: braking dives).
  EXPECT_NEAR(av.inertia_load[1], -1e4 * 1.5, 1e-9);
}

}  // namespace
}  // namespace vbi::vehicle
