vbi_add_module(coupling
  SOURCES src/modal_kernels.cpp src/horner_kernels.cpp src/modal_bridge.cpp src/full_bridge.cpp src/tyre_channels.cpp src/vbi_system.cpp src/vbi_group.cpp src/quasi_static.cpp
  PUBLIC_DEPS vbi::integration vbi::fem vbi::vehicle vbi::road vbi::linsolve Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
