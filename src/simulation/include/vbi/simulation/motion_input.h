#pragma once
// A vehicle entry's longitudinal motion keys: speed_km_h / speed_m_s, acceleration_m_s2,
// [vehicles.speed_profile] (docs/vehicle-motion.md), checked with file:line:col errors.
#include "vbi/scene/document.h"
#include "vbi/simulation/case_spec.h"
#include "vbi/vehicle/motion.h"

namespace vbi::simulation {

/// Reads the motion keys of one [[vehicles]] entry into `v` (speed_m_s, acceleration_m_s2,
/// profile_*); v.start_m must already be set. Throws vbi::InputError naming the key.
void read_vehicle_motion(const scene::Table& t, VehicleSpec& v);

/// The motion law of a vehicle spec: empty (constant speed_m_s), constant acceleration, or
/// the speed profile with its stations taken relative to the start position.
vehicle::Motion motion_of(const VehicleSpec& v);

}  // namespace vbi::simulation
