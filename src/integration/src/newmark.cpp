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

void check_state(const SecondOrderSystem& system, const Vector& limits, long step, double t,
                 const Vector& d, const Vector& v, const Vector& a) {
  // The common case, vectorised; the loop below only runs to name the culprit.
  const bool limited = limits.size() == d.size();
  if (d.allFinite() && v.allFinite() && a.allFinite() &&
      (!limited || (d.array().abs() <= limits.array()).all()))
    return;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    int k = static_cast<int>(i);
    if (!std::isfinite(d[i]))
      throw DivergenceError(step, t,
                            fmt::format("displacement of {} is {}", system.dof_name(k), d[i]));
    if (!std::isfinite(v[i]))
      throw DivergenceError(step, t, fmt::format("velocity of {} is {}", system.dof_name(k), v[i]));
    if (!std::isfinite(a[i]))
      throw DivergenceError(step, t,
                            fmt::format("acceleration of {} is {}", system.dof_name(k), a[i]));
    if (limited && std::abs(d[i]) > limits[i])
      throw DivergenceError(
          step, t,
          fmt::format("displacement of {} reached {:.4g}, beyond the runaway limit {:.4g}",
                      system.dof_name(k), d[i], limits[i]));
  }
}

void notify(const std::vector<Subscription>& observers, const StepState& s, bool last) {
  for (const auto& sub : observers)
    if (sub.observer != nullptr &&
        (s.step % std::max<long>(1, sub.every) == 0 || (last && sub.and_last)))
      sub.observer->on_step(s);
}

}  // namespace

void integrate(SecondOrderSystem& system, const NewmarkParameters& p, const Schedule& schedule,
               Vector d, Vector v, const std::vector<Subscription>& observers) {
  if (!(schedule.dt > 0) || schedule.steps < 1)
    throw Error(
        fmt::format("bad time schedule: dt = {} s, steps = {}", schedule.dt, schedule.steps));
  if (!(p.beta > 0 && p.beta <= 0.5 && p.gamma >= 0.5 && p.gamma <= 1.0))
    throw InputError(
        fmt::format("Newmark parameters beta = {}, gamma = {} outside 0 < beta <= 1/2, "
                    "1/2 <= gamma <= 1",
                    p.beta, p.gamma));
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
  Vector d_pred(n), v_pred(n);
  for (long step = 1; step <= schedule.steps; ++step) {
    t = schedule.t0 + static_cast<double>(step) * dt;
    d_pred = d + dt * v + (dt * dt * (0.5 - p.beta)) * a;
    v_pred = v + (dt * (1.0 - p.gamma)) * a;
    // (Eigen evaluates these into the pre-sized vectors: no allocation in the loop.)
    system.solve_acceleration(t, c, d_pred, v_pred, a);
    d = d_pred + c.beta_dt2 * a;
    v = v_pred + c.gamma_dt * a;
    check_state(system, limits, step, t, d, v, a);
    system.accept_step(t, d, v, a);
    notify(observers, StepState{step, t, d, v, a}, step == schedule.steps);
  }
}

}  // namespace vbi::integration
