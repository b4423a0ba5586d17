#pragma once
// A 12-DOF three-axle truck (the paper's model: body y, z, roll, pitch, yaw; front axle
// y, z, roll; rear tandem y, z, roll, pitch) built from what an engineer knows: axle loads,
// axle spacings, track, centre-of-gravity height, unsprung masses, and target frequencies
// with damping ratios. Formulas and sources: docs/vehicle-builder.md.
#include <array>
#include <string>

#include "vbi/vehicle/vehicle.h"

namespace vbi::vehicle {

struct TruckTargets {
  std::string name = "truck";
  std::array<double, 3> axle_load_N{};       ///< N, > 0: front, tandem axle 2, tandem axle 3
  std::array<double, 2> axle_spacing_m{};    ///< m, > 0: axle 1-2, axle 2-3
  double track_m = 1.8;                      ///< m, > 0: tyre centre to tyre centre
  double cg_height_m = 1.5;                  ///< m, > 0: sprung body centre of gravity above road
  std::array<double, 3> unsprung_mass_kg{};  ///< kg, > 0, per axle (axle, wheels, brakes)
  double bounce_hz = 1.8;                    ///< Hz, > 0: body bounce
  double pitch_hz = 2.2;                     ///< Hz, > 0: body pitch
  double front_hop_hz = 10.0;                ///< Hz, > bounce: front axle hop
  double rear_hop_hz = 10.0;         ///< Hz, > bounce: rear tandem hop (bounce of the tandem)
  double body_damping_ratio = 0.10;  ///< -, [0, 1): body bounce and pitch
  double axle_damping_ratio = 0.10;  ///< -, [0, 1): axle hop (suspension + tyre dampers)
  double wheel_radius_m = 0.52;      ///< m, > 0: axle centre height
  std::array<double, 3> body_size_m{8.0, 2.4, 2.0};  ///< m: length, width, height (box inertias)
};

/// Builds the truck; its undamped eigenfrequencies on a rigid road equal the targets (to
/// 1e-9 relative) and its static tyre loads the axle loads. Throws vbi::InputError naming the
/// target that cannot be met.
VehicleModel build_three_axle_truck(const TruckTargets& targets);

/// The vertical-plane frequencies of an assembled truck built above (Hz): bounce, pitch,
/// front hop, rear hop, each the mode whose kinetic energy is largest in that DOF.
std::array<double, 4> truck_vertical_frequencies_hz(const VehicleModel& model,
                                                    const AssembledVehicle& av);

}  // namespace vbi::vehicle
