#pragma once
// Longitudinal motion law of a vehicle's reference point: distance travelled s(t), speed
// v(t) and acceleration a(t), with the inverse t(s). The law is piecewise constant
// acceleration, so x(t) is closed form, monotone (a vehicle never reverses) and t(s) is
// exact. Three forms: constant speed; constant acceleration from the start speed (a
// braking vehicle stops at zero speed and stays); a speed profile by station, where v^2
// is linear in distance between table stations (constant acceleration over each
// interval: the kinematics of uniform braking/traction, v^2 = v0^2 + 2 a s), constant
// speed before the first and after the last station. See docs/vehicle-motion.md.
#include <limits>
#include <vector>

namespace vbi::vehicle {

class Motion {
 public:
  /// Constant speed v (m/s, > 0).
  static Motion uniform(double v);
  /// Start speed v0 (m/s, > 0), constant acceleration a (m/s^2, any sign); a < 0 stops the
  /// vehicle at t = v0 / |a| and holds it there.
  static Motion constant_acceleration(double v0, double a);
  /// Speed table: distance_m[i] (m, along the travel direction from the start position,
  /// strictly ascending, may be negative = before the start), speed_m_s[i] (m/s, > 0; the last
  /// may be 0: the vehicle stops at that station). Throws std::invalid_argument on bad tables
  /// (the scene reader checks first and names the key).
  static Motion profile(const std::vector<double>& distance_m,
                        const std::vector<double>& speed_m_s);

  double distance(double t) const;      ///< m travelled since t = 0 (t >= 0)
  double speed(double t) const;         ///< m/s (>= 0)
  double acceleration(double t) const;  ///< m/s^2, along the travel direction
  /// First time (s) the reference point has travelled s metres; +inf if it stops before.
  double time_at(double s) const;
  /// Time (s) the vehicle comes to rest; +inf if it never does.
  double stop_time() const;
  /// Largest speed (m/s) over [0, t_end].
  double max_speed(double t_end) const;
  bool empty() const { return segments_.empty(); }

 private:
  struct Segment {
    double t0 = 0, s0 = 0, v0 = 0, a = 0;
    double t1 = std::numeric_limits<double>::infinity();  ///< end time of the segment
  };
  const Segment& at(double t) const;
  std::vector<Segment> segments_;
};

}  // namespace vbi::vehicle
