// The coupled solver's algebra against independent forms of the same equations:
// the block elimination against one monolithic dense solve, the modal bridge with a
// complete basis against the full FE bridge, the vehicle's equilibrium start, and the
// runaway limit in physical units in both forms.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "vbi/bridges/simple_beam.h"
#include "vbi/core/error.h"
#include "vbi/coupling/full_bridge.h"
#include "vbi/coupling/modal_bridge.h"
#include "vbi/coupling/vbi_system.h"
#include "vbi/fem/assembly.h"
#include "vbi/fem/deck.h"
#include "vbi/simulation/vehicle_input.h"

namespace vbi::coupling {
namespace {

struct SmallBeam {
  bridges::GeneratedBridge bridge;
  fem::AssembledModel system;
  fem::ModalResult modes;  ///< every mode, from a dense generalised eigensolve
  SmallBeam() {
    bridges::SimpleBeamParameters p;
    p.elements = 8;
    bridge = bridges::generate_simple_beam(p);
    system = fem::assemble(bridge.model);
    // All modes by a dense solve of K phi = omega^2 M phi (independent of the Lanczos solver).
    const Matrix K(system.K), M(system.M);
    Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> es(K, M);
    modes.omega = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    modes.frequency_hz = modes.omega / (2.0 * std::numbers::pi);
    modes.shapes = es.eigenvectors();  // M-orthonormal
    modes.shapes_full = system.T * modes.shapes;
  }
};

const SmallBeam& beam() {
  static const SmallBeam b;
  return b;
}

VehicleInstance quarter_car(double start_x) {
  VehicleInstance v;
  v.name = "car";
  v.model = simulation::load_vehicle_preset("quarter-car");
  v.assembled = vehicle::assemble(v.model);
  v.speed = 20.0;
  v.start_x = start_x;
  return v;
}

constexpr double kA0 = 0.3, kA1 = 2e-6;  // Rayleigh coefficients, 1/s and s

TEST(ModalBridge, WithEveryModeEqualsTheFullBridge) {
  const auto& b = beam();
  FullBridge full(b.system, kA0, kA1, 100.0);
  ModalBridge modal(b.modes, rayleigh_modal_damping(b.modes.omega, kA0, kA1));
  const Matrix& phi = b.modes.shapes;
  for (double x : {3.3, 15.0, 26.1}) {
    const auto w = fem::deck_point_weights(b.bridge.model, b.bridge.deck, x, 0.0);
    const Vector uf = full.project(w.vertical), um = modal.project(w.vertical);
    // A displacement q_full = phi q_modal seen through either row is the same number.
    const Vector um_from_full = phi.transpose() * uf;
    EXPECT_LT((um - um_from_full).norm(), 1e-9 * um.norm()) << "x = " << x;
  }
  // The effective operators agree: phi A_m^-1 phi^T f = A_f^-1 f for a complete basis.
  const double beta_dt2 = 0.25 * 1e-6, gamma_dt = 0.5 * 1e-3;
  auto af = full.effective(beta_dt2, gamma_dt);
  auto am = modal.effective(beta_dt2, gamma_dt);
  ASSERT_NE(am->inverse_diagonal(), nullptr);
  Matrix f = Matrix::Random(full.size(), 2);
  Matrix xf = f;
  af->solve_in_place(xf);
  Matrix xm = phi.transpose() * f;
  am->solve_in_place(xm);
  const Matrix xm_full = phi * xm;
  EXPECT_LT((xf - xm_full).norm(), 1e-8 * xf.norm());
  // The same operator is shared, not rebuilt, for the same step size.
  EXPECT_EQ(af.get(), full.effective(beta_dt2, gamma_dt).get());
}

// A modal bridge that keeps only some mode-shape rows (a numbers-only run keeps the deck's)
// gives every projection of a kept DOF exactly as the bridge with every row, through both
// the per-weight path and the fused cubic path, and refuses DOFs and full displacements it
// cannot give. The kept rows are scattered and stored in reverse order, so an index that
// used the DOF number instead of its kept column would read another DOF's row.
TEST(ModalBridge, KeptRowsProjectLikeEveryRow) {
  const auto& b = beam();
  const Vector zeta = rayleigh_modal_damping(b.modes.omega, kA0, kA1);
  const ModalBridge every(b.modes, zeta);
  const Matrix& full = b.modes.shapes_full;  // full DOFs x modes
  fem::ModeRows rows;
  rows.column.assign(static_cast<std::size_t>(full.rows()), -1);
  std::vector<int> kept;
  for (int dof = 1; dof < full.rows(); dof += 3) kept.push_back(dof);
  Matrix by_dof(full.cols(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto col = static_cast<Eigen::Index>(kept.size() - 1 - i);
    rows.column[static_cast<std::size_t>(kept[i])] = static_cast<int>(col);
    by_dof.col(col) = full.row(kept[i]).transpose();
  }
  rows.own(std::move(by_dof));
  Vector bound = Vector::Zero(b.modes.omega.size());
  for (Eigen::Index m = 0; m < bound.size(); ++m) bound[m] = full.col(m).cwiseAbs().maxCoeff();
  const ModalBridge some(rows, b.modes.omega, zeta, bound);

  std::vector<CubicTerm> terms;
  fem::DofWeights weights;
  for (std::size_t i = 0; i < kept.size(); i += 2) {
    CubicTerm t;
    t.dof = kept[i];
    for (int p = 0; p < 4; ++p) t.c[p] = 0.25 * (p + 1) + 0.01 * static_cast<double>(i);
    terms.push_back(t);
    weights.push_back({kept[i], 1.0 + 0.1 * static_cast<double>(i)});
  }
  EXPECT_TRUE(some.project(weights) == every.project(weights));
  Matrix a = Matrix::Zero(every.size(), 4), c = Matrix::Zero(every.size(), 4);
  every.add_cubic_projection(terms.data(), static_cast<int>(terms.size()), a);
  some.add_cubic_projection(terms.data(), static_cast<int>(terms.size()), c);
  EXPECT_TRUE(a == c);
  EXPECT_GT(a.norm(), 0.0);
  // Not kept: an error, never another row or a zero.
  EXPECT_THROW(some.project(fem::DofWeights{{0, 1.0}}), Error);
  CubicTerm missing;
  missing.dof = 0;
  EXPECT_THROW(some.add_cubic_projection(&missing, 1, c), Error);
  EXPECT_THROW(some.full_displacement(Vector::Zero(some.size())), Error);
  EXPECT_THROW(some.full_displacements(Matrix::Zero(some.size(), 2)), Error);
}

TEST(VbiSystem, BlockEliminationEqualsAMonolithicSolve) {
  const auto& b = beam();
  ModalBridge bridge(b.modes, rayleigh_modal_damping(b.modes.omega, kA0, kA1));
  const VehicleInstance car = quarter_car(-4.0);  // the tyre at x = -4 + 0
  VbiSystem sys(b.bridge.model, b.bridge.deck, bridge, {car}, nullptr);
  const int nb = sys.bridge_size(), n = sys.size(), nv = n - nb;
  const double dt = 2e-3, t = 0.6;  // tyre at x = 8 m, on the deck
  const integration::StepCoefficients c{dt, 0.25 * dt * dt, 0.5 * dt};
  // A predictor with the tyre pressed onto the deck (compressive force stays positive).
  Vector dp = 1e-4 * Vector::Random(n), vp = 1e-3 * Vector::Random(n);
  Vector a(n);
  sys.solve_acceleration(t, c, dp, vp, a);

  // Monolithic: A a = f with the tyre spring-damper between deck and vehicle.
  const auto& tyre = car.model.tyres[0];
  const auto& av = car.assembled;
  const double x = car.tyre_x(0, t);
  const Vector U =
      bridge.project(fem::deck_point_weights(b.bridge.model, b.bridge.deck, x, 0.0).vertical);
  const Vector Bv = av.bz[0];
  const Matrix Kv = av.K - tyre.kz * Bv * Bv.transpose();
  const Matrix Cv = av.C - tyre.cz * Bv * Bv.transpose();
  const Vector cb =
      2.0 * rayleigh_modal_damping(b.modes.omega, kA0, kA1).cwiseProduct(b.modes.omega);
  const Vector kb = b.modes.omega.cwiseAbs2();
  const double s = c.beta_dt2 * tyre.kz + c.gamma_dt * tyre.cz;
  const double delta = U.dot(dp.head(nb)) - Bv.dot(dp.tail(nv));
  const double rate = U.dot(vp.head(nb)) - Bv.dot(vp.tail(nv));
  const double f0 = tyre.kz * delta + tyre.cz * rate, W = av.static_load[0];
  Matrix A = Matrix::Zero(n, n);
  Vector rhs(n);
  A.topLeftCorner(nb, nb) = (Vector::Ones(nb) + c.gamma_dt * cb + c.beta_dt2 * kb).asDiagonal();
  A.topLeftCorner(nb, nb) += s * U * U.transpose();
  A.topRightCorner(nb, nv) = -s * U * Bv.transpose();
  A.bottomLeftCorner(nv, nb) = -s * Bv * U.transpose();
  A.bottomRightCorner(nv, nv) = av.M + c.gamma_dt * Cv + c.beta_dt2 * Kv + s * Bv * Bv.transpose();
  rhs.head(nb) = -(cb.cwiseProduct(vp.head(nb)) + kb.cwiseProduct(dp.head(nb))) - U * (W + f0);
  rhs.tail(nv) = -(Cv * vp.tail(nv) + Kv * dp.tail(nv)) + Bv * f0;
  const Vector a_mono = A.partialPivLu().solve(rhs);
  EXPECT_LT((a - a_mono).norm(), 1e-9 * a_mono.norm());
  EXPECT_TRUE(sys.channels().active(0));
}

// The tyre damper sees the full rate of the deck under the moving tyre, U.v + x' (dU/dx).d
// (VbiSystem::set_convective_damping). The modal step forms (dU/dx).d inside its fused sweep
// over the modes; here dU/dx comes from a central difference of the projected deck row
// (error h^2/6 times the third derivative of the cubic interpolation: ~1e-9 relative at
// h = 1e-4 m) and the coupled step from a monolithic solve of the same equations.
TEST(VbiSystem, TyreDamperSeesTheDeckSlopeUnderTheMovingTyre) {
  const auto& b = beam();
  ModalBridge bridge(b.modes, rayleigh_modal_damping(b.modes.omega, kA0, kA1));
  VehicleInstance car = quarter_car(-4.0);
  car.model.tyres[0].cz = 2e4;  // N s/m: a stiff tyre damper, so the rate matters
  car.assembled = vehicle::assemble(car.model);
  const int nb = bridge.size(), nv = car.assembled.size(), n = nb + nv;
  const double dt = 2e-3, t = 0.6;  // tyre at x = 8 m, inside the third element
  const integration::StepCoefficients c{dt, 0.25 * dt * dt, 0.5 * dt};
  // A deflected, moving deck: the static shape of a midspan load gives the deck a slope.
  auto row = [&](double at) {
    return Vector(
        bridge.project(fem::deck_point_weights(b.bridge.model, b.bridge.deck, at, 0.0).vertical));
  };
  const Vector mid = row(15.0);
  Vector dp = Vector::Zero(n), vp = Vector::Zero(n);
  const Vector q_static = mid.cwiseQuotient(b.modes.omega.cwiseAbs2());
  dp.head(nb) = -0.01 * q_static / mid.dot(q_static);  // 10 mm down at midspan
  vp.head(nb) = 1e-2 * Vector::Random(nb) / std::sqrt(static_cast<double>(nb));
  dp.tail(nv) = 1e-4 * Vector::Random(nv);
  vp.tail(nv) = 1e-3 * Vector::Random(nv);

  const auto& tyre = car.model.tyres[0];
  const auto& av = car.assembled;
  const double x = car.tyre_x(0, t), h = 1e-4;
  const Vector U = row(x), dU = (row(x + h) - row(x - h)) / (2.0 * h);
  const Vector Bv = av.bz[0];
  const Matrix Kv = av.K - tyre.kz * Bv * Bv.transpose();
  const Matrix Cv = av.C - tyre.cz * Bv * Bv.transpose();
  const Vector cb =
      2.0 * rayleigh_modal_damping(b.modes.omega, kA0, kA1).cwiseProduct(b.modes.omega);
  const Vector kb = b.modes.omega.cwiseAbs2();
  const double s = c.beta_dt2 * tyre.kz + c.gamma_dt * tyre.cz, W = av.static_load[0];
  auto monolithic = [&](bool convective) {
    const double delta = U.dot(dp.head(nb)) - Bv.dot(dp.tail(nv));
    double rate = U.dot(vp.head(nb)) - Bv.dot(vp.tail(nv));
    if (convective) rate += car.speed * dU.dot(dp.head(nb));
    const double f0 = tyre.kz * delta + tyre.cz * rate;
    Matrix A = Matrix::Zero(n, n);
    Vector rhs(n);
    A.topLeftCorner(nb, nb) = (Vector::Ones(nb) + c.gamma_dt * cb + c.beta_dt2 * kb).asDiagonal();
    A.topLeftCorner(nb, nb) += s * U * U.transpose();
    A.topRightCorner(nb, nv) = -s * U * Bv.transpose();
    A.bottomLeftCorner(nv, nb) = -s * Bv * U.transpose();
    A.bottomRightCorner(nv, nv) =
        av.M + c.gamma_dt * Cv + c.beta_dt2 * Kv + s * Bv * Bv.transpose();
    rhs.head(nb) = -(cb.cwiseProduct(vp.head(nb)) + kb.cwiseProduct(dp.head(nb))) - U * (W + f0);
    rhs.tail(nv) = -(Cv * vp.tail(nv) + Kv * dp.tail(nv)) + Bv * f0;
    return Vector(A.partialPivLu().solve(rhs));
  };
  const Vector with = monolithic(true), without = monolithic(false);
  // The slope term is far above the tolerance, so the comparison tells the two apart.
  ASSERT_GT((with - without).norm(), 1e-5 * with.norm());
  for (bool convective : {true, false}) {
    VbiSystem sys(b.bridge.model, b.bridge.deck, bridge, {car}, nullptr);
    sys.set_convective_damping(convective);
    Vector a(n);
    sys.solve_acceleration(t, c, dp, vp, a);
    const Vector& ref = convective ? with : without;
    EXPECT_LT((a - ref).norm(), 1e-7 * ref.norm()) << "convective " << convective;
    EXPECT_TRUE(sys.channels().active(0));
  }
}

TEST(VbiSystem, EquilibriumStartHasNoVehicleAcceleration) {
  const auto& b = beam();
  ModalBridge bridge(b.modes, rayleigh_modal_damping(b.modes.omega, kA0, kA1));
  road::RoughnessSpec rough;
  rough.gd_n0 = 256e-6;  // class C: the start position matters
  auto road = std::make_shared<road::HarmonicProfile>(rough);
  VbiSystem sys(b.bridge.model, b.bridge.deck, bridge, {quarter_car(-10.0)}, road);
  const int n = sys.size(), nb = sys.bridge_size();
  Vector d0 = Vector::Zero(n), v0 = Vector::Zero(n), a0(n);
  d0.tail(n - nb) = sys.equilibrium_state(0.0);
  EXPECT_GT(d0.tail(n - nb).cwiseAbs().maxCoeff(), 1e-5);  // the road lifted it
  sys.initial_acceleration(0.0, d0, v0, a0);
  EXPECT_LT(a0.tail(n - nb).cwiseAbs().maxCoeff(), 1e-9 * 9.81);
  EXPECT_LT(a0.head(nb).cwiseAbs().maxCoeff(), 1e-12);  // off the deck, bridge at rest
}

TEST(VbiSystem, RunawayLimitIsAPhysicalDisplacementInBothForms) {
  const auto& b = beam();
  FullBridge full(b.system, kA0, kA1, 100.0);
  ModalBridge modal(b.modes, rayleigh_modal_damping(b.modes.omega, kA0, kA1));
  const Vector lf = full.coordinate_limits(100.0), lm = modal.coordinate_limits(100.0);
  EXPECT_EQ(lf.minCoeff(), 100.0);
  EXPECT_EQ(lf.maxCoeff(), 100.0);
  // A mode at its limit moves some translation DOF by exactly 100 m.
  for (Eigen::Index m = 0; m < lm.size(); ++m) {
    double largest = 0;
    for (Eigen::Index dof = 0; dof < b.modes.shapes_full.rows(); ++dof)
      if (dof % fem::kDofsPerNode < 3)
        largest = std::max(largest, std::abs(b.modes.shapes_full(dof, m)));
    EXPECT_NEAR(lm[m] * largest, 100.0, 1e-9) << "mode " << m;
  }
  // Mass-normalised modes of a 1,080 t beam have amplitudes far from metres: the old limit
  // of 100 in modal units was a different physical deflection for every mode.
  EXPECT_GT(lm.maxCoeff() / lm.minCoeff(), 1.5);
  VbiSystem sys(b.bridge.model, b.bridge.deck, modal, {quarter_car(-4.0)}, nullptr);
  const Vector limits = sys.displacement_limits();
  EXPECT_EQ(limits.head(sys.bridge_size()), lm);
  EXPECT_EQ(limits.tail(sys.size() - sys.bridge_size()).minCoeff(), 100.0);
}

}  // namespace
}  // namespace vbi::coupling
