# Module render: off-screen OpenGL (OSMesa) frames, PNG files, animations.
# libOSMesa is not linked: it is opened with dlopen when the first frame is drawn
# (src/gl_api.cpp), so that a process without frames never loads Mesa and LLVM. Only
# OSMesa's and OpenGL's headers are needed to build.
vbi_add_module(render
  SOURCES src/image.cpp src/png.cpp src/colour_map.cpp src/shader.cpp src/gl_api.cpp
          src/gl_context.cpp src/engine.cpp src/osmesa_engine.cpp src/camera.cpp src/settings.cpp
          src/font_atlas.cpp src/mesh_builder.cpp src/renderer.cpp src/animation.cpp src/layout.cpp
  PUBLIC_DEPS vbi::core vbi::fem vbi::vehicle Eigen3::Eigen
  PRIVATE_DEPS PNG::PNG Freetype::Freetype fmt::fmt ${CMAKE_DL_LIBS})
target_include_directories(vbi_render PRIVATE ${OSMESA_INCLUDE_DIRS})
