#include "vbi/simulation/motion_input.h"

#include <fmt/format.h>

namespace vbi::simulation {

using scene::Range;
using scene::Table;

void read_vehicle_motion(const scene::Table& t, VehicleSpec& v) {
  const bool has_kmh = t.has("speed_km_h"), has_ms = t.has("speed_m_s");
  const auto profile = t.optional_table("speed_profile");
  if (profile) {
    for (const char* key : {"speed_km_h", "speed_m_s", "acceleration_m_s2"})
      if (t.has(key))
        t.fail(key, "cannot be combined with [speed_profile]: the profile gives the speed");
    const Table& p = *profile;
    v.profile_station_m = p.numbers("station_m", Range::closed(-1e5, 1e5, "m"), 2, 10000);
    const bool p_kmh = p.has("speed_km_h");
    if (p_kmh == p.has("speed_m_s"))
      p.fail(p_kmh ? "speed_m_s" : "speed_km_h", "give exactly one of speed_km_h and speed_m_s");
    const char* key = p_kmh ? "speed_km_h" : "speed_m_s";
    v.profile_speed_m_s = p.numbers(
        key, Range::closed(0.0, p_kmh ? 500.0 : 1000.0, p_kmh ? "km/h" : "m/s"), 2, 10000);
    if (p_kmh)
      for (double& s : v.profile_speed_m_s) s /= 3.6;
    const auto& st = v.profile_station_m;
    const auto& sp = v.profile_speed_m_s;
    if (sp.size() != st.size())
      p.fail(key, fmt::format("needs one speed per station ({}), got {}", st.size(), sp.size()));
    for (std::size_t i = 1; i < st.size(); ++i)
      if (!(st[i] > st[i - 1]))
        p.fail("station_m", fmt::format("stations must be strictly ascending; station_m[{}] = {:g} "
                                        "follows {:g}",
                                        i, st[i], st[i - 1]));
    for (std::size_t i = 0; i + 1 < sp.size(); ++i)
      if (!(sp[i] > 0.0))
        p.fail(key, fmt::format("{}[{}] is 0: only the last station may have zero speed (the "
                                "vehicle stops there)",
                                key, i));
    if (sp.back() == 0.0 && v.start_m >= st.back())
      p.fail("station_m",
             fmt::format("the vehicle starts at start_m = {:g} m, at or past the station {:g} m "
                         "where it stops",
                         v.start_m, st.back()));
    p.finish();
    v.speed_m_s = motion_of(v).speed(0.0);
    return;
  }
  if (has_kmh == has_ms)
    t.fail(has_kmh ? "speed_m_s" : "speed_km_h", "give exactly one of speed_km_h and speed_m_s");
  v.speed_m_s = has_kmh ? t.number("speed_km_h", {0.0, 500.0, true, false, "km/h"}) / 3.6
                        : t.number("speed_m_s", {0.0, 1000.0, true, false, "m/s"});
  // |a| up to 3 g: beyond emergency braking of any road vehicle, but admits test cases.
  v.acceleration_m_s2 = t.number("acceleration_m_s2", Range::closed(-30.0, 30.0, "m/s^2"), 0.0);
}

vehicle::Motion motion_of(const VehicleSpec& v) {
  if (!v.profile_station_m.empty()) {
    std::vector<double> d;
    for (double s : v.profile_station_m) d.push_back(s - v.start_m);
    return vehicle::Motion::profile(d, v.profile_speed_m_s);
  }
  if (v.acceleration_m_s2 != 0.0)
    return vehicle::Motion::constant_acceleration(v.speed_m_s, v.acceleration_m_s2);
  return {};
}

}  // namespace vbi::simulation
