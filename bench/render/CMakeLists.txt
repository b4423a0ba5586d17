# Frames per second at 1280x720 with 4x MSAA, split into drawing, read-back and PNG encoding,
# and the default study's own frame (the arch bridge at 960x540) stage by stage.
vbi_add_bench(bench_render SOURCES bench_render.cpp bench_arch_frame.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/render/scenes.cpp
  DEPS vbi::render vbi::simulation TBB::tbb)
target_include_directories(bench_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/render)
target_compile_definitions(bench_render PRIVATE VBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
