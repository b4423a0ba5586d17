# Module road: library target vbi_road (see cmake/VbiWarnings.cmake, vbi_add_module).
vbi_add_module(road
  SOURCES src/iso8608.cpp src/harmonic.cpp src/tabulated.cpp src/surface.cpp src/sampled.cpp
          src/profile_cache.cpp
  PUBLIC_DEPS vbi::core)
