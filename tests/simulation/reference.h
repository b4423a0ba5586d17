#pragma once
// Independent references for the verification cases, written apart from the
// solver under test: analytic sine modes of a simply supported Euler-Bernoulli
// beam (not FE modes), a rigid vehicle with bounce and optional pitch on
// linear springs, classical fourth-order Runge-Kutta (not Newmark), and
// Fryba's closed-form series for the moving constant force.
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

namespace vbi::testing {

/// Midspan deflection (m, downward positive) of a simply supported beam under a
/// constant force P moving at speed v, at time t (0 <= t <= L/v). L. Fryba,
/// Vibration of Solids and Structures under Moving Loads (1999), eq. (1.29):
/// w = (2 P L^3 / (pi^4 EI)) sum_j [sin(j w t) - (alpha/j) sin(w_j t)] / (j^2 (j^2 - alpha^2))
/// sin(j pi x / L).
inline double fryba_midspan(double P, double L, double EI, double m, double v, double t,
                            int terms = 400) {
  const double pi = std::numbers::pi;
  const double omega = pi * v / L;
  const double omega1 = (pi / L) * (pi / L) * std::sqrt(EI / m);
  const double alpha = omega / omega1;
  double sum = 0.0;
  for (int j = 1; j <= terms; ++j) {
    double s = std::sin(j * pi / 2.0);
    if (s == 0.0 || std::abs(s) < 1e-12) continue;
    double jd = j, den = jd * jd - alpha * alpha;
    double term;
    if (std::abs(den) < 1e-9) {
      // j = alpha: the limit of [sin(j w t) - (alpha/j) sin(w_j t)] / (j^2 - alpha^2) as alpha -> j
      // with w fixed, (sin(j w t) - j w t cos(j w t)) / (2 j^2), found by l'Hopital.
      double a = jd * omega * t;
      term = (std::sin(a) - a * std::cos(a)) / (2.0 * jd * jd) / (jd * jd);
    } else {
      double omegaj = jd * jd * omega1;
      term = (std::sin(jd * omega * t) - (alpha / jd) * std::sin(omegaj * t)) / (jd * jd * den);
    }
    sum += term * s;
  }
  return 2.0 * P * L * L * L / (std::pow(pi, 4) * EI) * sum;
}

struct ReferenceAxle {
  double offset = 0.0;  ///< m behind the front axle (>= 0)
  double lever = 0.0;   ///< m, signed distance ahead of the centre of mass
  double k = 0.0;       ///< N/m
  double c = 0.0;       ///< N s/m (tyre damper)
};

struct ReferenceVehicle {
  double mass = 0.0;     ///< kg
  double inertia = 0.0;  ///< kg m^2 (pitch); 0 = no pitch DOF
  std::vector<ReferenceAxle> axles;
};

struct ReferenceBeam {
  double L = 0, EI = 0, m = 0;
  int modes = 30;
};

struct ReferenceResult {
  double w_mid_min = 0.0;        ///< m, upward positive (so negative under load)
  double body_acc_absmax = 0.0;  ///< m/s^2
  std::vector<double> t, w_mid, body_acc;
};

/// Front-axle motion: x(t) = v0 t + a t^2 / 2 (a >= 0 here: the accelerating case), and a
/// road r(x) with slope r'(x) under every axle (x in beam coordinates, support at 0).
struct ReferenceMotion {
  double v0 = 0.0;                                 ///< m/s
  double a = 0.0;                                  ///< m/s^2, >= 0
  std::function<double(double)> road, road_slope;  ///< m, -; empty = smooth
  /// Tyre damper rate includes the convective deck term v dw/dx (the full time derivative of
  /// the deck height under the moving wheel).
  bool deck_slope_in_damper = true;
};

inline ReferenceResult modal_series_reference(const ReferenceBeam& beam,
                                              const ReferenceVehicle& veh,
                                              const ReferenceMotion& motion, double dt);

/// The vehicle starts in static equilibrium on a rigid road with its front axle at
/// x = 0; the run ends when the last axle leaves the beam.
inline ReferenceResult modal_series_reference(const ReferenceBeam& beam,
                                              const ReferenceVehicle& veh, double v, double dt) {
  return modal_series_reference(beam, veh, ReferenceMotion{v, 0.0, {}, {}, true}, dt);
}

/// The same with the motion law and road of `motion`. The tyre force is
/// F = k (w + r - u) + c d/dt (w + r - u), d/dt w(x(t), t) = w_t + x' w_x, d/dt r = x' r'.
inline ReferenceResult modal_series_reference(const ReferenceBeam& beam,
                                              const ReferenceVehicle& veh,
                                              const ReferenceMotion& motion, double dt) {
  const double pi = std::numbers::pi, g = 9.81;
  const int N = beam.modes;
  const bool pitch = veh.inertia > 0.0;
  const std::size_t na = veh.axles.size();
  // Static axle loads by statics of the rigid body.
  std::vector<double> W(na);
  if (na == 1) {
    W[0] = veh.mass * g;
  } else {
    double s1 = veh.axles[0].lever, s2 = veh.axles[1].lever;
    W[0] = veh.mass * g * (-s2) / (s1 - s2);
    W[1] = veh.mass * g * s1 / (s1 - s2);
  }
  std::vector<double> omega(N);
  for (int n = 0; n < N; ++n)
    omega[n] = std::pow((n + 1) * pi / beam.L, 2) * std::sqrt(beam.EI / beam.m);
  // State: q[N], qd[N], z, zd, th, thd.
  const int S = 2 * N + 4;
  auto deriv = [&](double t, const std::vector<double>& y, std::vector<double>& dy,
                   double* zdd_out) {
    dy.assign(S, 0.0);
    double zdd = 0, thdd = 0;
    std::vector<double> force(N, 0.0);
    const double xf = motion.v0 * t + 0.5 * motion.a * t * t, xd = motion.v0 + motion.a * t;
    for (std::size_t a = 0; a < na; ++a) {
      double x = xf - veh.axles[a].offset;
      bool on = x >= 0.0 && x <= beam.L;
      double w = 0.0, w_rate = 0.0;
      if (on)
        for (int n = 0; n < N; ++n) {
          const double kn = (n + 1) * pi / beam.L;
          w += y[n] * std::sin(kn * x);
          w_rate += y[N + n] * std::sin(kn * x);
          if (motion.deck_slope_in_damper) w_rate += xd * y[n] * kn * std::cos(kn * x);
        }
      const double r = motion.road ? motion.road(x) : 0.0;
      const double r_rate = motion.road_slope ? xd * motion.road_slope(x) : 0.0;
      double u = y[2 * N] + veh.axles[a].lever * y[2 * N + 2];
      double ud = y[2 * N + 1] + veh.axles[a].lever * y[2 * N + 3];
      // Compression positive, relative to static.
      double F = veh.axles[a].k * (w + r - u) + veh.axles[a].c * (w_rate + r_rate - ud);
      zdd += F / veh.mass;
      if (pitch) thdd += veh.axles[a].lever * F / veh.inertia;
      if (on)
        for (int n = 0; n < N; ++n) force[n] -= (W[a] + F) * std::sin((n + 1) * pi * x / beam.L);
    }
    for (int n = 0; n < N; ++n) {
      dy[n] = y[N + n];
      // Modal mass of sin(n pi x / L) is m L / 2.
      dy[N + n] = -omega[n] * omega[n] * y[n] + force[n] * 2.0 / (beam.m * beam.L);
    }
    dy[2 * N] = y[2 * N + 1];
    dy[2 * N + 1] = zdd;
    dy[2 * N + 2] = y[2 * N + 3];
    dy[2 * N + 3] = thdd;
    if (zdd_out) *zdd_out = zdd;
  };
  double last_offset = 0;
  for (const auto& a : veh.axles) last_offset = std::max(last_offset, a.offset);
  // Last axle leaves the beam: v0 t + a t^2 / 2 = L + offset.
  const double s_end = beam.L + last_offset;
  const double t_end =
      motion.a > 0.0
          ? 2.0 * s_end / (motion.v0 + std::sqrt(motion.v0 * motion.v0 + 2.0 * motion.a * s_end))
          : s_end / motion.v0;
  const long steps = static_cast<long>(std::ceil(t_end / dt));
  const double h = t_end / static_cast<double>(steps);
  std::vector<double> y(S, 0.0), k1, k2, k3, k4, tmp(S);
  ReferenceResult r;
  auto record = [&](double t) {
    double w = 0;
    for (int n = 0; n < N; ++n) w += y[n] * std::sin((n + 1) * pi / 2.0);
    std::vector<double> dy;
    double zdd = 0;
    deriv(t, y, dy, &zdd);
    r.t.push_back(t);
    r.w_mid.push_back(w);
    r.body_acc.push_back(zdd);
    r.w_mid_min = std::min(r.w_mid_min, w);
    r.body_acc_absmax = std::max(r.body_acc_absmax, std::abs(zdd));
  };
  record(0.0);
  for (long s = 0; s < steps; ++s) {
    double t = h * static_cast<double>(s);
    deriv(t, y, k1, nullptr);
    for (int i = 0; i < S; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
    deriv(t + 0.5 * h, tmp, k2, nullptr);
    for (int i = 0; i < S; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
    deriv(t + 0.5 * h, tmp, k3, nullptr);
    for (int i = 0; i < S; ++i) tmp[i] = y[i] + h * k3[i];
    deriv(t + h, tmp, k4, nullptr);
    for (int i = 0; i < S; ++i) y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    record(t + h);
  }
  return r;
}

}  // namespace vbi::testing
