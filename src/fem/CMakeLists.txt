# Module fem: 3D frame model, sections, assembly, static and modal analysis, VTK output.
vbi_add_module(fem
  SOURCES src/section.cpp src/model.cpp src/element.cpp src/dof_map.cpp src/assembly.cpp
          src/interpolation.cpp src/deck.cpp src/modal.cpp src/mode_cache.cpp src/vtk.cpp
          src/calculix.cpp
  PUBLIC_DEPS vbi::core Eigen3::Eigen
  PRIVATE_DEPS vbi::linsolve)
