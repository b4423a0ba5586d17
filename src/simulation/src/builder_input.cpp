#include "vbi/simulation/builder_input.h"

#include <fmt/format.h>

#include "vbi/core/error.h"
#include "vbi/vehicle/builder.h"

namespace vbi::simulation {

using scene::Range;
using scene::Table;

vehicle::VehicleModel read_built_vehicle(const Table& table) {
  for (const char* key : {"type", "bodies", "suspensions", "tyres"})
    if (table.has(key))
      table.fail(key, "cannot be combined with [builder]: the builder makes the bodies and tyres");
  vehicle::TruckTargets t;
  t.name = table.string("name", "truck");
  (void)table.string("description", "");
  if (table.has("sources")) (void)table.strings("sources");
  const Table b = table.table("builder");
  (void)b.choice("kind", {"three-axle-truck"});
  auto triple = [&](const char* key, const Range& r) {
    const auto v = b.numbers(key, r, 3, 3);
    return std::array<double, 3>{v[0], v[1], v[2]};
  };
  const auto kN = triple("axle_loads_kN", {0.0, 1e4, true, false, "kN"});
  for (int i = 0; i < 3; ++i) t.axle_load_N[i] = 1e3 * kN[i];
  const auto s = b.numbers("axle_spacings_m", {0.0, 30.0, true, false, "m"}, 2, 2);
  t.axle_spacing_m = {s[0], s[1]};
  t.track_m = b.number("track_m", {0.5, 4.0, false, false, "m"});
  t.cg_height_m = b.number("cg_height_m", {0.0, 5.0, true, false, "m"});
  t.unsprung_mass_kg = triple("unsprung_masses_kg", {0.0, 1e4, true, false, "kg"});
  const Range hz{0.0, 100.0, true, false, "Hz"};
  t.bounce_hz = b.number("bounce_hz", hz);
  t.pitch_hz = b.number("pitch_hz", hz);
  t.front_hop_hz = b.number("front_hop_hz", hz);
  t.rear_hop_hz = b.number("rear_hop_hz", hz);
  const Range ratio{0.0, 1.0, false, true, ""};
  t.body_damping_ratio = b.number("body_damping_ratio", ratio);
  t.axle_damping_ratio = b.number("axle_damping_ratio", ratio);
  t.wheel_radius_m = b.number("wheel_radius_m", {0.0, 2.0, true, false, "m"}, t.wheel_radius_m);
  if (b.has("body_size_m")) t.body_size_m = triple("body_size_m", {0.0, 30.0, true, false, "m"});
  b.finish();
  try {
    vehicle::VehicleModel vm = vehicle::build_three_axle_truck(t);
    (void)vehicle::assemble(vm);
    return vm;
  } catch (const Error& e) {
    // The builder names the target; point at the builder table.
    throw InputError(b.location(), b.path(), e.what());
  }
}

}  // namespace vbi::simulation
