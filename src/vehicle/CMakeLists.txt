# Module vehicle: library target vbi_vehicle (see cmake/VbiWarnings.cmake, vbi_add_module).
vbi_add_module(vehicle
  SOURCES src/vehicle.cpp src/motion.cpp src/builder.cpp
  PUBLIC_DEPS vbi::core Eigen3::Eigen)
