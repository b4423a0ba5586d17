#include "vbi/integration/newmark.h"

#include <fmt/format.h>

#include <cmath>

#include "vbi/core/error.h"

namespace vbi::integration {

double NewmarkParameters::critical_omega_dt() const {
  if (unconditionally_stable()) return std::numeric_limits<double>::infinity();
  // Undamped stability limit (Hughes, eq. 9.1.30): Omega_crit = 1 / sqrt(gamma/2 - beta).
  double denom = 0.5 * gamma - beta;
  return denom > 0 ? 1.0 / std::sqrt(denom) : std::numeric_limits<double>::infinity();
}

namespace {

// `who` (empty for a run of its own) prefixes the quantity: which member of a lockstep group.
void check_state(const SecondOrderSystem& system, const Vector& limits, long step, double t,
                 const Vector& d, const Vector& v, const Vector& a, const std::string& who = {}) {
  // The common case, vectorised; the loop below only runs to name the culprit.
  const bool limited = limits.size() == d.size();
  if (d.allFinite() && v.allFinite() && a.allFinite() &&
      (!limited || (d.array().abs() <= limits.array()).all()))
    return;
  auto fail = [&](const std::string& quantity) {
    throw DivergenceError(step, t, who.empty() ? quantity : who + ": " + quantity);
  };
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    int k = static_cast<int>(i);
    if (!std::isfinite(d[i]))
      fail(fmt::format("displacement of {} is {}", system.dof_name(k), d[i]));
    if (!std::isfinite(v[i])) fail(fmt::format("velocity of {} is {}", system.dof_name(k), v[i]));
    if (!std::isfinite(a[i]))
      fail(fmt::format("acceleration of {} is {}", system.dof_name(k), a[i]));
    if (limited && std::abs(d[i]) > limits[i])
      fail(fmt::format("displacement of {} reached {:.4g}, beyond the runaway limit {:.4g}",
                       system.dof_name(k), d[i], limits[i]));
  }
}

/// The corrector of the step, the check of the new state and the predictor of the next
/// step in one pass over the DOFs (Hughes 9.1): d = d~ + beta dt^2 a, v = v~ + gamma dt a,
/// then d~ = d + dt v + dt^2 (1/2 - beta) a, v~ = v + dt (1 - gamma) a into the predictor
/// vectors. `bound` is the runaway limit per DOF (the largest double where there is none), so
/// one comparison also catches NaN and infinity. Returns false if some DOF is not finite or
/// beyond its limit (the caller then names it). Same arithmetic, term for term, as the
/// vector expressions it replaces.
// Branch-free (an integer flag per DOF) so the loop vectorises; compiled twice, for
// baseline x86-64 and for AVX2 (without FMA, so the arithmetic is the same, rounding
// included), chosen once by the CPU's features. SSE2 has no 64-bit integer compare, so only
// the AVX2 copy is vectorised.
[[gnu::always_inline]] inline bool correct_and_predict_body(
    long n, const double* __restrict bound, double beta_dt2, double gamma_dt, double dt, double c_d,
    double c_v, double* __restrict d, double* __restrict v, const double* __restrict a,
    double* __restrict d_pred, double* __restrict v_pred) {
  constexpr double kMax = std::numeric_limits<double>::max();
  long bad = 0;
  for (long i = 0; i < n; ++i) {
    const double ai = a[i];
    const double di = d_pred[i] + beta_dt2 * ai;
    const double vi = v_pred[i] + gamma_dt * ai;
    d[i] = di;
    v[i] = vi;
    bad += static_cast<long>(!(std::abs(di) <= bound[i])) +
           static_cast<long>(!(std::abs(vi) <= kMax)) + static_cast<long>(!(std::abs(ai) <= kMax));
    d_pred[i] = di + dt * vi + c_d * ai;
    v_pred[i] = vi + c_v * ai;
  }
  return bad == 0;
}

bool correct_and_predict_default(long n, const double* bound, double beta_dt2, double gamma_dt,
                                 double dt, double c_d, double c_v, double* d, double* v,
                                 const double* a, double* d_pred, double* v_pred) {
  return correct_and_predict_body(n, bound, beta_dt2, gamma_dt, dt, c_d, c_v, d, v, a, d_pred,
                                  v_pred);
}

#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("avx2")]] bool correct_and_predict_avx2(long n, const double* bound, double beta_dt2,
                                                      double gamma_dt, double dt, double c_d,
                                                      double c_v, double* d, double* v,
                                                      const double* a, double* d_pred,
                                                      double* v_pred) {
  return correct_and_predict_body(n, bound, beta_dt2, gamma_dt, dt, c_d, c_v, d, v, a, d_pred,
                                  v_pred);
}
bool have_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
#endif

bool correct_and_predict(long n, const double* bound, double beta_dt2, double gamma_dt, double dt,
                         double c_d, double c_v, double* d, double* v, const double* a,
                         double* d_pred, double* v_pred) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = have_avx2();  // decided once; thread-safe initialisation
  if (avx2)
    return correct_and_predict_avx2(n, bound, beta_dt2, gamma_dt, dt, c_d, c_v, d, v, a, d_pred,
                                    v_pred);
#endif
  return correct_and_predict_default(n, bound, beta_dt2, gamma_dt, dt, c_d, c_v, d, v, a, d_pred,
                                     v_pred);
}

void notify(const std::vector<Subscription>& observers, const StepState& s, bool last) {
  for (const auto& sub : observers)
    if (sub.observer != nullptr &&
        (s.step % std::max<long>(1, sub.every) == 0 || (last && sub.and_last)))
      sub.observer->on_step(s);
}

void check_schedule(const NewmarkParameters& p, const Schedule& schedule) {
  if (!(schedule.dt > 0) || schedule.steps < 1)
    throw Error(
        fmt::format("bad time schedule: dt = {} s, steps = {}", schedule.dt, schedule.steps));
  if (!(p.beta > 0 && p.beta <= 0.5 && p.gamma >= 0.5 && p.gamma <= 1.0))
    throw InputError(
        fmt::format("Newmark parameters beta = {}, gamma = {} outside 0 < beta <= 1/2, "
                    "1/2 <= gamma <= 1",
                    p.beta, p.gamma));
}

}  // namespace

void integrate(SecondOrderSystem& system, const NewmarkParameters& p, const Schedule& schedule,
               Vector d, Vector v, const std::vector<Subscription>& observers) {
  check_schedule(p, schedule);
  const int n = system.size();
  if (d.size() != n || v.size() != n) throw Error("initial state does not match the system size");
  Vector a(n);
  const Vector limits = system.displacement_limits();
  double t = schedule.t0;
  system.initial_acceleration(t, d, v, a);
  check_state(system, limits, 0, t, d, v, a);
  system.accept_step(t, d, v, a);
  notify(observers, StepState{0, t, d, v, a}, false);

  const double dt = schedule.dt;
  const StepCoefficients c{dt, p.beta * dt * dt, p.gamma * dt};
  const double c_d = dt * dt * (0.5 - p.beta), c_v = dt * (1.0 - p.gamma);
  // Per DOF the bound the fused pass compares |d| with: the limit, or the largest double.
  Vector bound = Vector::Constant(n, std::numeric_limits<double>::max());
  if (limits.size() == n) bound = limits.cwiseMin(std::numeric_limits<double>::max());
  Vector d_pred = d + dt * v + c_d * a, v_pred = v + c_v * a;
  for (long step = 1; step <= schedule.steps; ++step) {
    t = schedule.t0 + static_cast<double>(step) * dt;
    system.solve_acceleration(t, c, d_pred, v_pred, a);
    if (!correct_and_predict(n, bound.data(), c.beta_dt2, c.gamma_dt, dt, c_d, c_v, d.data(),
                             v.data(), a.data(), d_pred.data(), v_pred.data()))
      check_state(system, limits, step, t, d, v, a);  // throws, naming the DOF
    system.accept_step(t, d, v, a);
    notify(observers, StepState{step, t, d, v, a}, step == schedule.steps);
  }
}

std::vector<std::exception_ptr> integrate_lockstep(
    LockstepSystem& group, const NewmarkParameters& p, const Schedule& schedule,
    std::vector<Vector> d, std::vector<Vector> v,
    const std::vector<std::vector<Subscription>>& observers) {
  check_schedule(p, schedule);
  const int members = group.members();
  const auto m = static_cast<std::size_t>(members);
  if (d.size() != m || v.size() != m || observers.size() != m)
    throw Error("lockstep group: one initial state and observer list per member");
  std::vector<std::exception_ptr> errors(m);
  std::vector<Vector> a(m), limits(m), bound(m), d_pred(m), v_pred(m);
  std::vector<int> live;
  const double dt = schedule.dt;
  const StepCoefficients c{dt, p.beta * dt * dt, p.gamma * dt};
  const double c_d = dt * dt * (0.5 - p.beta), c_v = dt * (1.0 - p.gamma);
  // Step 0, member by member, exactly as integrate() starts.
  for (int r = 0; r < members; ++r) {
    const auto k = static_cast<std::size_t>(r);
    SecondOrderSystem& system = group.member(r);
    const int n = system.size();
    if (d[k].size() != n || v[k].size() != n)
      throw Error("initial state does not match the system size");
    a[k].resize(n);
    limits[k] = system.displacement_limits();
    try {
      system.initial_acceleration(schedule.t0, d[k], v[k], a[k]);
      check_state(system, limits[k], 0, schedule.t0, d[k], v[k], a[k], group.member_name(r));
    } catch (const DivergenceError&) {
      errors[k] = std::current_exception();
      continue;
    }
    system.accept_step(schedule.t0, d[k], v[k], a[k]);
    notify(observers[k], StepState{0, schedule.t0, d[k], v[k], a[k]}, false);
    bound[k] = Vector::Constant(n, std::numeric_limits<double>::max());
    if (limits[k].size() == n) bound[k] = limits[k].cwiseMin(std::numeric_limits<double>::max());
    d_pred[k] = d[k] + dt * v[k] + c_d * a[k];
    v_pred[k] = v[k] + c_v * a[k];
    live.push_back(r);
  }
  std::vector<const Vector*> dp(m), vp(m);
  std::vector<Vector*> ap(m);
  for (std::size_t k = 0; k < m; ++k) {
    dp[k] = &d_pred[k];
    vp[k] = &v_pred[k];
    ap[k] = &a[k];
  }
  std::vector<int> still;
  for (long step = 1; step <= schedule.steps && !live.empty(); ++step) {
    const double t = schedule.t0 + static_cast<double>(step) * dt;
    group.solve_accelerations(t, c, live, dp.data(), vp.data(), ap.data());
    still.clear();
    for (const int r : live) {
      const auto k = static_cast<std::size_t>(r);
      SecondOrderSystem& system = group.member(r);
      if (!correct_and_predict(system.size(), bound[k].data(), c.beta_dt2, c.gamma_dt, dt, c_d, c_v,
                               d[k].data(), v[k].data(), a[k].data(), d_pred[k].data(),
                               v_pred[k].data())) {
        try {
          check_state(system, limits[k], step, t, d[k], v[k], a[k], group.member_name(r));
        } catch (const DivergenceError&) {
          errors[k] = std::current_exception();
          continue;  // this member stops here; the others go on
        }
      }
      system.accept_step(t, d[k], v[k], a[k]);
      notify(observers[k], StepState{step, t, d[k], v[k], a[k]}, step == schedule.steps);
      still.push_back(r);
    }
    live.swap(still);
  }
  return errors;
}

}  // namespace vbi::integration
