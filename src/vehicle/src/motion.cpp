#include "vbi/vehicle/motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vbi::vehicle {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

Motion Motion::uniform(double v) { return constant_acceleration(v, 0.0); }

Motion Motion::constant_acceleration(double v0, double a) {
  if (!(v0 > 0.0) || !std::isfinite(v0) || !std::isfinite(a))
    throw std::invalid_argument("Motion: start speed must be > 0 and acceleration finite");
  Motion m;
  Segment s{0.0, 0.0, v0, a};
  if (a < 0.0) {
    s.t1 = v0 / -a;
    m.segments_.push_back(s);
    // At rest from the stop on: v0^2 / (2 |a|) travelled.
    m.segments_.push_back({s.t1, v0 * v0 / (-2.0 * a), 0.0, 0.0});
  } else {
    m.segments_.push_back(s);
  }
  return m;
}

Motion Motion::profile(const std::vector<double>& d, const std::vector<double>& v) {
  if (d.empty() || d.size() != v.size())
    throw std::invalid_argument("Motion: the speed table needs equal, non-empty columns");
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!std::isfinite(d[i]) || !std::isfinite(v[i]) || v[i] < 0.0)
      throw std::invalid_argument("Motion: table entries must be finite, speeds >= 0");
    if (i > 0 && !(d[i] > d[i - 1]))
      throw std::invalid_argument("Motion: stations must be strictly ascending");
    if (v[i] == 0.0 && i + 1 < d.size())
      throw std::invalid_argument("Motion: only the last station may have zero speed");
  }
  // Speed at the start (s = 0): v^2 interpolated linearly in s, held outside the table.
  double v_start = v.front();
  if (0.0 >= d.back()) {
    v_start = v.back();
  } else {
    for (std::size_t i = 0; i + 1 < d.size(); ++i)
      if (0.0 >= d[i] && 0.0 < d[i + 1]) {
        const double u = (0.0 - d[i]) / (d[i + 1] - d[i]);
        v_start = std::sqrt(v[i] * v[i] + u * (v[i + 1] * v[i + 1] - v[i] * v[i]));
      }
  }
  if (!(v_start > 0.0))
    throw std::invalid_argument("Motion: the speed at the start position must be > 0");
  std::vector<double> ps{0.0}, pv{v_start};
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0.0) ps.push_back(d[i]), pv.push_back(v[i]);

  Motion m;
  double t = 0.0;
  for (std::size_t i = 0; i + 1 < ps.size(); ++i) {
    const double ds = ps[i + 1] - ps[i];
    // Constant acceleration from v_i to v_{i+1} over ds: a = (v_{i+1}^2 - v_i^2) / (2 ds),
    // duration 2 ds / (v_i + v_{i+1}) (finite also when v_{i+1} = 0).
    const double a = (pv[i + 1] * pv[i + 1] - pv[i] * pv[i]) / (2.0 * ds);
    const double T = 2.0 * ds / (pv[i] + pv[i + 1]);
    m.segments_.push_back({t, ps[i], pv[i], a, t + T});
    t += T;
  }
  m.segments_.push_back({t, ps.back(), pv.back(), 0.0, kInf});
  return m;
}

const Motion::Segment& Motion::at(double t) const {
  // Few segments: a linear scan is cheaper than a search, and the common case is one segment.
  for (const auto& s : segments_)
    if (t < s.t1) return s;
  return segments_.back();
}

double Motion::distance(double t) const {
  const Segment& s = at(t);
  const double tau = t - s.t0;
  return s.s0 + s.v0 * tau + 0.5 * s.a * tau * tau;
}

double Motion::speed(double t) const {
  const Segment& s = at(t);
  return std::max(0.0, s.v0 + s.a * (t - s.t0));
}

double Motion::acceleration(double t) const { return at(t).a; }

double Motion::time_at(double target) const {
  for (const auto& s : segments_) {
    const double tau_end = s.t1 - s.t0;
    const double s_end =
        std::isfinite(s.t1) ? s.s0 + s.v0 * tau_end + 0.5 * s.a * tau_end * tau_end : kInf;
    if (target > s_end) continue;
    const double ds = target - s.s0;
    if (ds <= 0.0) return s.t0;
    if (s.v0 == 0.0 && s.a == 0.0) return kInf;  // at rest, never gets there
    // Root of s.v0 tau + a tau^2 / 2 = ds in the cancellation-free form.
    const double disc = s.v0 * s.v0 + 2.0 * s.a * ds;
    if (disc < 0.0) return kInf;
    return s.t0 + 2.0 * ds / (s.v0 + std::sqrt(disc));
  }
  return kInf;
}

double Motion::stop_time() const {
  const Segment& last = segments_.back();
  return last.v0 == 0.0 && last.a == 0.0 ? last.t0 : kInf;
}

double Motion::max_speed(double t_end) const {
  double m = 0.0;
  for (const auto& s : segments_) {
    if (s.t0 > t_end) break;
    m = std::max({m, s.v0, speed(std::min(s.t1, t_end))});
  }
  return m;
}

}  // namespace vbi::vehicle
