include(GoogleTest)

# vbi_add_test(NAME SOURCES ... DEPS ... LABELS ... [TIMEOUT s])
# One GoogleTest executable per module folder; each test case becomes a ctest
# test carrying the given labels (unit, verification, golden, report).
function(vbi_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} vbi_options GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE
    VBI_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VBI_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  # A list of labels must reach set_tests_properties as one escaped argument.
  string(REPLACE ";" "\\;" _labels "${ARG_LABELS}")
  gtest_discover_tests(${name}
    # A run-local mode cache: tests never read or fill the user's (docs/mode-cache.md).
    PROPERTIES LABELS "${_labels}" TIMEOUT ${ARG_TIMEOUT}
               ENVIRONMENT "XDG_CACHE_HOME=${PROJECT_BINARY_DIR}/test-cache"
    DISCOVERY_TIMEOUT 60)
endfunction()

# The tests of a file of hand-written vector kernels once more at each narrower SIMD level
# (vbi/core/simd.h: VBI_SIMD caps it), so a machine with AVX-512 checks the AVX2 and
# portable variants too.
function(vbi_add_simd_levels name prefix)
  foreach(level avx2 baseline)
    add_test(NAME ${prefix}.AllAtVbiSimd_${level} COMMAND ${name})
    set_tests_properties(${prefix}.AllAtVbiSimd_${level} PROPERTIES LABELS unit
      ENVIRONMENT "VBI_SIMD=${level}")
  endforeach()
endfunction()

add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(linsolve)
add_subdirectory(fem)
add_subdirectory(vehicle)
add_subdirectory(road)
add_subdirectory(integration)
add_subdirectory(coupling)
add_subdirectory(bridges)
add_subdirectory(simulation)
add_subdirectory(render)
add_subdirectory(media)
add_subdirectory(report)
add_subdirectory(cli)
add_subdirectory(export)
