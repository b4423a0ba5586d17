vbi_add_test(test_scene SOURCES test_document.cpp DEPS vbi::scene LABELS unit)
# Minimised inputs from fuzz/fuzz_scene; they reach the case readers, hence vbi::simulation.
vbi_add_test(test_scene_fuzz SOURCES test_fuzz_regressions.cpp DEPS vbi::scene vbi::simulation LABELS unit)
# The fuzz harness itself runs every checked-in corpus input (fuzz/corpus) in each build,
# so the regression inputs are replayed with gcc and under the debug preset's sanitizers.
target_sources(test_scene_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_scene.cpp)
target_link_libraries(test_scene_fuzz PRIVATE vbi::fem vbi::road)
target_compile_definitions(test_scene_fuzz PRIVATE VBI_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/fuzz/corpus")
