# vbi compare's comparison of two results folders, on frames drawn by the test arch.
vbi_add_test(test_media
  SOURCES test_compare.cpp test_render_keys.cpp test_frames_threads.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../render/scenes.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/../render/lsan_suppressions.cpp
  DEPS vbi::media vbi::render vbi::simulation nlohmann_json::nlohmann_json TBB::tbb LABELS unit)
target_include_directories(test_media PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../render)
