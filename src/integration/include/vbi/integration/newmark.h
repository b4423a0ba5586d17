#pragma once
// Newmark-beta time integration of M a + C v + K d = f(t), written against an
// interface: the integrator forms predictors and asks the system for the new
// acceleration; it never sees a matrix or knows whether the bridge is modal or
// full FE, nor how contact is resolved.
//
// Predictor-corrector form (Newmark 1959; Hughes, The Finite Element Method, 9.1):
//   d~ = d + dt v + dt^2 (1/2 - beta) a,   v~ = v + dt (1 - gamma) a
//   solve M a' + C (v~ + gamma dt a') + K (d~ + beta dt^2 a') = f(t + dt) for a'
//   d' = d~ + beta dt^2 a',                 v' = v~ + gamma dt a'
// This is algebraically the paper's Eqs. (33)-(38), where the paper's alpha is
// our beta and its beta our gamma.
#include <Eigen/Core>
#include <exception>
#include <limits>
#include <string>
#include <vector>

namespace vbi::integration {

using Vector = Eigen::VectorXd;

struct NewmarkParameters {
  double beta = 0.25;  ///< (0, 0.5]; 1/4 average acceleration, 1/6 linear acceleration
  double gamma = 0.5;  ///< [0.5, 1]; 1/2 gives no numerical damping
  static NewmarkParameters average_acceleration() { return {0.25, 0.5}; }
  static NewmarkParameters linear_acceleration() { return {1.0 / 6.0, 0.5}; }
  /// 2 beta >= gamma >= 1/2 (Hughes 9.1.2).
  bool unconditionally_stable() const { return gamma >= 0.5 && 2.0 * beta >= gamma; }
  /// Largest stable omega*dt for conditionally stable pairs (infinity if unconditional).
  double critical_omega_dt() const;
};

/// What the system needs to turn predictors into the new acceleration.
struct StepCoefficients {
  double dt = 0.0;        ///< s
  double beta_dt2 = 0.0;  ///< beta dt^2, s^2
  double gamma_dt = 0.0;  ///< gamma dt, s
};

class SecondOrderSystem {
 public:
  virtual ~SecondOrderSystem() = default;
  virtual int size() const = 0;
  /// a0 from M a0 = f(t0) - C v0 - K d0.
  virtual void initial_acceleration(double t0, const Vector& d0, const Vector& v0, Vector& a0) = 0;
  /// The new acceleration for the predictors at time t (see file comment).
  virtual void solve_acceleration(double t, const StepCoefficients& c, const Vector& d_pred,
                                  const Vector& v_pred, Vector& a) = 0;
  /// Commits internal state (e.g. contact) once the step is accepted.
  virtual void accept_step(double /*t*/, const Vector& /*d*/, const Vector& /*v*/,
                           const Vector& /*a*/) {}
  /// Human-readable name of DOF i, for divergence messages.
  virtual std::string dof_name(int i) const { return "DOF " + std::to_string(i); }
  /// Per DOF, |d_i| beyond limits[i] means the run has blown up (in the DOF's own units:
  /// a modal form scales its physical limit per mode). Empty: no limit.
  virtual Vector displacement_limits() const { return {}; }
};

struct StepState {
  long step;  ///< 0 is the initial state
  double t;   ///< s
  const Vector& d;
  const Vector& v;
  const Vector& a;
};

/// Output, rendering and progress subscribe to the loop with a cadence.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const StepState& state) = 0;
};

struct Subscription {
  StepObserver* observer = nullptr;
  long every = 1;        ///< called on steps 0, every, 2 every, ...
  bool and_last = true;  ///< ... and on the last step, whatever its number
};

struct Schedule {
  double t0 = 0.0;  ///< s
  double dt = 0.0;  ///< s, > 0
  long steps = 0;   ///< >= 1
};

/// Runs the schedule. Throws vbi::DivergenceError (step, time, quantity) on a
/// non-finite state or a displacement beyond the system's limit.
void integrate(SecondOrderSystem& system, const NewmarkParameters& p, const Schedule& schedule,
               Vector d0, Vector v0, const std::vector<Subscription>& observers);

/// Systems of the same size taken through one schedule step by step together (the road
/// realisations of one case): the group is asked for every live member's new acceleration
/// at once, so it can share the work that is the same for all of them (a modal bridge's
/// rows under tyres that are at the same place in every member). Each member's arithmetic
/// must be the one its own integrate() would do, so that its results are the same bits.
class LockstepSystem {
 public:
  virtual ~LockstepSystem() = default;
  virtual int members() const = 0;
  /// Member r as a system of its own: size, initial acceleration, accept_step, DOF names and
  /// limits are asked of it directly.
  virtual SecondOrderSystem& member(int r) = 0;
  /// The new accelerations at time t of the members listed in `live` (increasing): a[r] from
  /// d_pred[r], v_pred[r] for r in live; the others' entries are not touched (they may be
  /// null).
  virtual void solve_accelerations(double t, const StepCoefficients& c,
                                   const std::vector<int>& live, const Vector* const* d_pred,
                                   const Vector* const* v_pred, Vector* const* a) = 0;
  /// Who member r is in a divergence message, e.g. "realisation 3 (seed 45)".
  virtual std::string member_name(int r) const { return "member " + std::to_string(r); }
};

/// Runs the schedule for every member of `group` in lockstep: per member the same steps,
/// checks, accept_step calls and observer notifications, in the same order, as integrate()
/// would do for it alone (observers[r] are member r's). A member that diverges stops there
/// and the others go on: the result holds, per member, null or its vbi::DivergenceError
/// (step, time and quantity, prefixed by member_name).
std::vector<std::exception_ptr> integrate_lockstep(
    LockstepSystem& group, const NewmarkParameters& p, const Schedule& schedule,
    std::vector<Vector> d0, std::vector<Vector> v0,
    const std::vector<std::vector<Subscription>>& observers);

}  // namespace vbi::integration
