vbi_add_module(scene
  SOURCES src/document.cpp src/prescan.cpp
  PUBLIC_DEPS vbi::core
  PRIVATE_DEPS tomlplusplus::tomlplusplus fmt::fmt)
