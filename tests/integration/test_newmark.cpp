#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "vbi/core/error.h"
#include "vbi/integration/newmark.h"

namespace vbi::integration {
namespace {

// m a + c v + k d = f0 sin(w t): one DOF, solved exactly for the new acceleration.
class Oscillator : public SecondOrderSystem {
 public:
  Oscillator(double m, double c, double k, double f0, double w)
      : m_(m), c_(c), k_(k), f0_(f0), w_(w) {}
  int size() const override { return 1; }
  void initial_acceleration(double t, const Vector& d, const Vector& v, Vector& a) override {
    a[0] = (force(t) - c_ * v[0] - k_ * d[0]) / m_;
  }
  void solve_acceleration(double t, const StepCoefficients& s, const Vector& dp, const Vector& vp,
                          Vector& a) override {
    a[0] = (force(t) - c_ * vp[0] - k_ * dp[0]) / (m_ + s.gamma_dt * c_ + s.beta_dt2 * k_);
  }
  Vector displacement_limits() const override { return Vector::Constant(1, 1e6); }

 private:
  double force(double t) const { return f0_ * std::sin(w_ * t); }
  double m_, c_, k_, f0_, w_;
};

struct Recorder : StepObserver {
  std::vector<double> t, d, v;
  void on_step(const StepState& s) override {
    t.push_back(s.t);
    d.push_back(s.d[0]);
    v.push_back(s.v[0]);
  }
};

// Free undamped vibration from d0 = 1: exact d = cos(wn t). The largest error over the
// record (at whole periods the phase error's first-order effect vanishes, hiding the order).
double max_error(const NewmarkParameters& p, double dt, double t_end) {
  const double wn = 2.0 * std::numbers::pi;
  Oscillator osc(1.0, 0.0, wn * wn, 0.0, 0.0);
  Recorder rec;
  long steps = std::lround(t_end / dt);
  integrate(osc, p, {0.0, dt, steps}, Vector::Constant(1, 1.0), Vector::Zero(1), {{&rec, 1}});
  double e = 0;
  for (std::size_t i = 0; i < rec.d.size(); ++i)
    e = std::max(e, std::abs(rec.d[i] - std::cos(wn * rec.t[i])));
  return e;
}

TEST(Newmark, AverageAccelerationConvergesWithOrderTwo) {
  // Halving dt must divide the error by 4 (second order; Hughes 9.1.3). Measured
  // order from three step sizes, tolerance 0.1 on the exponent.
  auto p = NewmarkParameters::average_acceleration();
  double e1 = max_error(p, 0.01, 2.0), e2 = max_error(p, 0.005, 2.0),
         e3 = max_error(p, 0.0025, 2.0);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1);
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.1);
}

TEST(Newmark, LinearAccelerationConvergesWithOrderTwo) {
  auto p = NewmarkParameters::linear_acceleration();
  double e1 = max_error(p, 0.01, 2.0), e2 = max_error(p, 0.005, 2.0);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1);
}

TEST(Newmark, AverageAccelerationConservesUndampedEnergy) {
  // The trapezoidal rule conserves the energy of a linear undamped system exactly
  // (Hughes 9.1.4); 10,000 steps of a coarse dt keep it to round-off (1e-10 relative).
  const double k = 40.0, m = 2.0;
  Oscillator osc(m, 0.0, k, 0.0, 0.0);
  Recorder rec;
  integrate(osc, NewmarkParameters::average_acceleration(), {0.0, 0.1, 10000},
            Vector::Constant(1, 0.3), Vector::Constant(1, -1.0), {{&rec, 1}});
  const double e0 = 0.5 * k * 0.09 + 0.5 * m * 1.0;
  for (std::size_t i = 0; i < rec.d.size(); i += 997) {
    double e = 0.5 * k * rec.d[i] * rec.d[i] + 0.5 * m * rec.v[i] * rec.v[i];
    EXPECT_NEAR(e / e0, 1.0, 1e-10) << "step " << i;
  }
}

TEST(Newmark, ForcedDampedResponseMatchesClosedFormSteadyState) {
  // Steady-state amplitude of m a + c v + k d = f0 sin(w t):
  // X = f0 / sqrt((k - m w^2)^2 + (c w)^2) (Chopra, Dynamics of Structures, eq. 3.2.3).
  const double m = 1.0, k = 100.0, c = 2.0, f0 = 5.0, w = 7.0;
  Oscillator osc(m, c, k, f0, w);
  Recorder rec;
  integrate(osc, NewmarkParameters::average_acceleration(), {0.0, 1e-3, 40000}, Vector::Zero(1),
            Vector::Zero(1), {{&rec, 1}});
  double peak = 0;
  for (std::size_t i = rec.d.size() * 3 / 4; i < rec.d.size(); ++i)
    peak = std::max(peak, std::abs(rec.d[i]));
  double exact = f0 / std::hypot(k - m * w * w, c * w);
  EXPECT_NEAR(peak / exact, 1.0, 2e-3);
}

TEST(Newmark, ObserverCadenceIncludesFirstAndLastStep) {
  Oscillator osc(1.0, 0.0, 1.0, 0.0, 0.0);
  Recorder rec;
  integrate(osc, NewmarkParameters::average_acceleration(), {0.0, 0.1, 10}, Vector::Zero(1),
            Vector::Zero(1), {{&rec, 4}});
  ASSERT_EQ(rec.t.size(), 4u);  // steps 0, 4, 8 and the last, 10
  EXPECT_DOUBLE_EQ(rec.t.back(), 1.0);
}

TEST(Newmark, UnstableStepStopsWithStepTimeAndQuantity) {
  // Linear acceleration is only conditionally stable: omega dt = 10 > 3.46 blows up.
  auto p = NewmarkParameters::linear_acceleration();
  EXPECT_NEAR(p.critical_omega_dt(), std::sqrt(12.0), 1e-12);
  Oscillator osc(1.0, 0.0, 100.0, 0.0, 0.0);
  try {
    integrate(osc, p, {0.0, 1.0, 1000}, Vector::Constant(1, 1.0), Vector::Zero(1), {});
    FAIL() << "expected divergence";
  } catch (const DivergenceError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("at step"), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("DOF 0"), std::string::npos) << msg;
  }
}

// a = 1 from rest, with a runaway limit of 2.1 m on d and, from `nan_from` s on, a NaN
// acceleration: average acceleration is exact for constant acceleration, d = t^2 / 2.
class Falling : public SecondOrderSystem {
 public:
  explicit Falling(double nan_from) : nan_from_(nan_from) {}
  int size() const override { return 1; }
  void initial_acceleration(double, const Vector&, const Vector&, Vector& a) override { a[0] = 1; }
  void solve_acceleration(double t, const StepCoefficients&, const Vector&, const Vector&,
                          Vector& a) override {
    a[0] = t >= nan_from_ ? std::numeric_limits<double>::quiet_NaN() : 1.0;
  }
  Vector displacement_limits() const override { return Vector::Constant(1, 2.1); }

 private:
  double nan_from_;
};

TEST(Newmark, StateCheckNamesTheFirstStepBeyondTheLimitOrNotFinite) {
  // d = 2.0 m at t = 2.0 s (step 20) is within 2.1 m; d = 2.205 m at step 21 is not.
  try {
    Falling f(1e9);
    integrate(f, NewmarkParameters::average_acceleration(), {0.0, 0.1, 100}, Vector::Zero(1),
              Vector::Zero(1), {});
    FAIL() << "expected the runaway limit";
  } catch (const DivergenceError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("at step 21 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("runaway limit"), std::string::npos) << msg;
  }
  // A NaN acceleration from t = 0.5 s (step 5) stops the run there, naming the quantity.
  try {
    Falling f(0.5 - 1e-9);
    integrate(f, NewmarkParameters::average_acceleration(), {0.0, 0.1, 100}, Vector::Zero(1),
              Vector::Zero(1), {});
    FAIL() << "expected a non-finite state";
  } catch (const DivergenceError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("at step 5 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("nan"), std::string::npos) << msg;
  }
}

// Oscillators stepped in lockstep, each exactly as on its own (the group only forwards).
class OscillatorGroup : public LockstepSystem {
 public:
  explicit OscillatorGroup(std::vector<Oscillator> members) : members_(std::move(members)) {}
  int members() const override { return static_cast<int>(members_.size()); }
  SecondOrderSystem& member(int r) override { return members_[static_cast<std::size_t>(r)]; }
  void solve_accelerations(double t, const StepCoefficients& c, const std::vector<int>& live,
                           const Vector* const* dp, const Vector* const* vp,
                           Vector* const* a) override {
    calls_.push_back(live);
    for (int r : live)
      members_[static_cast<std::size_t>(r)].solve_acceleration(t, c, *dp[r], *vp[r], *a[r]);
  }
  std::string member_name(int r) const override { return "oscillator " + std::to_string(r); }
  std::vector<std::vector<int>> calls_;  ///< the live list of every step

 private:
  std::vector<Oscillator> members_;
};

TEST(Newmark, LockstepGivesEachMembersOwnRunAndStopsOnlyTheOneThatDiverges) {
  // Linear acceleration with dt = 0.1 s: omega dt = 1 and 2 are stable, omega dt = 10 is
  // beyond sqrt(12) and blows up (Hughes 9.1.30) while the others run to the end.
  const auto p = NewmarkParameters::linear_acceleration();
  const Schedule schedule{0.0, 0.1, 200};
  const double k[3] = {100.0, 10000.0, 400.0};
  std::vector<Oscillator> members;
  for (double kk : k) members.emplace_back(1.0, 0.3, kk, 2.0, 3.0);
  OscillatorGroup group(members);
  Recorder rec[3];
  std::vector<std::vector<Subscription>> obs{{{&rec[0], 1}}, {{&rec[1], 1}}, {{&rec[2], 7}}};
  std::vector<Vector> d0(3, Vector::Constant(1, 0.5)), v0(3, Vector::Zero(1));
  const std::vector<std::exception_ptr> errors =
      integrate_lockstep(group, p, schedule, d0, v0, obs);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_FALSE(errors[0]);
  EXPECT_FALSE(errors[2]);
  ASSERT_TRUE(errors[1]);
  try {
    std::rethrow_exception(errors[1]);
  } catch (const DivergenceError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("at step"), std::string::npos) << msg;
    EXPECT_NE(msg.find("oscillator 1: "), std::string::npos) << msg;
    EXPECT_NE(msg.find("DOF 0"), std::string::npos) << msg;
  }
  // The member that diverged left the group: later steps were asked for 0 and 2 only.
  EXPECT_EQ(group.calls_.front(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(group.calls_.back(), (std::vector<int>{0, 2}));
  // Each survivor's record is its own run's, bit for bit, cadence and last step included.
  for (int r : {0, 2}) {
    Oscillator alone(1.0, 0.3, k[r], 2.0, 3.0);
    Recorder ref;
    integrate(alone, p, schedule, d0[0], v0[0], {{&ref, r == 0 ? 1L : 7L}});
    EXPECT_EQ(rec[r].t, ref.t) << r;
    EXPECT_EQ(rec[r].d, ref.d) << r;
    EXPECT_EQ(rec[r].v, ref.v) << r;
  }
  // The diverged member's observer saw the steps before the divergence only.
  EXPECT_LT(rec[1].t.size(), static_cast<std::size_t>(schedule.steps));
}

}  // namespace
}  // namespace vbi::integration
