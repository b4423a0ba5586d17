# Module render: off-screen OpenGL (OSMesa) frames, PNG files, animations.
vbi_add_module(render
  SOURCES src/image.cpp src/png.cpp src/colour_map.cpp src/shader.cpp src/gl_context.cpp
          src/engine.cpp src/osmesa_engine.cpp src/camera.cpp src/settings.cpp src/font_atlas.cpp
          src/mesh_builder.cpp src/renderer.cpp src/animation.cpp src/layout.cpp
  PUBLIC_DEPS vbi::core vbi::fem vbi::vehicle Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::OSMESA PNG::PNG Freetype::Freetype fmt::fmt)
