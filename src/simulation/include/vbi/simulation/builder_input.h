#pragma once
// A vehicle made by the truck builder from a [vehicle.builder] table (docs/vehicle-builder.md).
#include "vbi/scene/document.h"
#include "vbi/vehicle/vehicle.h"

namespace vbi::simulation {

/// `table` is the vehicle table holding `builder`; throws vbi::InputError naming the key.
vehicle::VehicleModel read_built_vehicle(const scene::Table& table);

}  // namespace vbi::simulation
