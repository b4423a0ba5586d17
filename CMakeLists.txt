cmake_minimum_required(VERSION 3.25)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR
    "vbi refuses in-source builds. Remove CMakeCache.txt and CMakeFiles/, then use a preset:\n"
    "  cmake --preset release && cmake --build --preset release")
endif()

project(vbi VERSION 0.3.0 LANGUAGES C CXX
  DESCRIPTION "Vehicle-bridge interaction: coupled dynamics, off-screen rendering and reports")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Eigen's heap blocks (every dynamic vector and matrix: the modal states, the rows at the
# tyres) start on a 64-byte cache line, so that the AVX-512 kernels' 64-byte loads of them do
# not straddle two lines; fixed-size objects keep Eigen's 16 bytes. Set for every target, as
# all code sharing Eigen objects must agree on it.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=64 EIGEN_MAX_STATIC_ALIGN_BYTES=16)

option(VBI_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VBI_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(VBI_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(VBI_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(VbiWarnings)
include(VbiDependencies)

# Where data files (shaders, fonts, scene presets) are found: the source tree for
# builds, the install prefix for installed binaries. Never the working directory.
set(VBI_SOURCE_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(VBI_INSTALL_DATA_DIR ${CMAKE_INSTALL_PREFIX}/share/vbi)

add_subdirectory(src)

if(VBI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VBI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VBI_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

install(DIRECTORY shaders scenes styles DESTINATION share/vbi)
