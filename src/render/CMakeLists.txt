# Module render: off-screen OpenGL (OSMesa) frames, PNG files, animations.
# libOSMesa is not linked: it is opened with dlopen when the first frame is drawn
# (src/gl_api.cpp), so that a process without frames never loads Mesa and LLVM. Only
# OSMesa's and OpenGL's headers are needed to build; without them (VBI_WITH_OSMESA OFF,
# cmake/VbiDependencies.cmake) the "osmesa" backend reports what to install.
if(VBI_WITH_OSMESA)
  set(_osmesa_sources src/gl_api.cpp src/gl_context.cpp src/osmesa_engine.cpp)
else()
  set(_osmesa_sources src/osmesa_unavailable.cpp)
endif()
vbi_add_module(render
  SOURCES src/image.cpp src/png.cpp src/colour_map.cpp src/shader.cpp ${_osmesa_sources}
          src/engine.cpp src/camera.cpp src/settings.cpp src/font_atlas.cpp src/mesh_builder.cpp
          src/renderer.cpp src/animation.cpp src/layout.cpp
  PUBLIC_DEPS vbi::core vbi::fem vbi::vehicle Eigen3::Eigen
  PRIVATE_DEPS PNG::PNG Freetype::Freetype fmt::fmt ${CMAKE_DL_LIBS})
if(VBI_WITH_OSMESA)
  target_include_directories(vbi_render PRIVATE ${VBI_OSMESA_INCLUDE_DIR} ${VBI_GLEXT_INCLUDE_DIR})
  target_compile_definitions(vbi_render PRIVATE VBI_WITH_OSMESA=1)
endif()
