# Frames per second at 1280x720 with 4x MSAA, split into drawing, read-back and PNG encoding.
vbi_add_bench(bench_render SOURCES bench_render.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/render/scenes.cpp
  DEPS vbi::render TBB::tbb)
target_include_directories(bench_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/render)
