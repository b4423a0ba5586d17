# Every dependency comes from a Debian 12 package; scripts/install-deps.sh installs
# them all. Each failure below names the package to install.
include(FindPackageHandleStandardArgs)
find_package(PkgConfig QUIET)

macro(vbi_require found pkg what)
  if(NOT ${found})
    message(FATAL_ERROR "vbi needs ${what}: install the Debian package '${pkg}' "
      "(apt-get install ${pkg}, or run scripts/install-deps.sh)")
  endif()
endmacro()

find_package(Eigen3 3.3 CONFIG QUIET)
vbi_require(Eigen3_FOUND libeigen3-dev "Eigen 3")

find_package(fmt CONFIG QUIET)
vbi_require(fmt_FOUND libfmt-dev "fmt")

find_package(nlohmann_json 3 CONFIG QUIET)
vbi_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")

find_package(CLI11 CONFIG QUIET)
vbi_require(CLI11_FOUND libcli11-dev "CLI11")

find_package(tomlplusplus CONFIG QUIET)
if(NOT tomlplusplus_FOUND AND PkgConfig_FOUND)
  pkg_check_modules(TOMLPP QUIET IMPORTED_TARGET tomlplusplus)
  if(TOMLPP_FOUND)
    add_library(tomlplusplus::tomlplusplus ALIAS PkgConfig::TOMLPP)
    set(tomlplusplus_FOUND TRUE)
  endif()
endif()
vbi_require(tomlplusplus_FOUND libtomlplusplus-dev "toml++")

find_package(spectra CONFIG QUIET)
if(NOT spectra_FOUND)
  find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h)
  if(SPECTRA_INCLUDE_DIR)
    add_library(Spectra::Spectra INTERFACE IMPORTED)
    target_include_directories(Spectra::Spectra INTERFACE ${SPECTRA_INCLUDE_DIR})
    set(spectra_FOUND TRUE)
  endif()
endif()
vbi_require(spectra_FOUND libspectra-dev "Spectra")

# SuiteSparse 5 in Debian 12 ships no CMake config: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND SUITESPARSE_CONFIG_LIBRARY)
  add_library(SuiteSparse::CHOLMOD INTERFACE IMPORTED)
  target_include_directories(SuiteSparse::CHOLMOD INTERFACE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(SuiteSparse::CHOLMOD INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
  set(CHOLMOD_FOUND TRUE)
endif()
vbi_require(CHOLMOD_FOUND libsuitesparse-dev "SuiteSparse CHOLMOD")

find_package(PNG QUIET)
vbi_require(PNG_FOUND libpng-dev "libpng")

find_package(Freetype QUIET)
vbi_require(FREETYPE_FOUND libfreetype-dev "FreeType")

# OSMesa: headers only. vbi opens libOSMesa.so.8 at run time when it draws a frame
# (src/render/src/gl_api.cpp); without the headers it builds for numbers only, with the
# null render backend, and a run asking for frames says what to install.
option(VBI_WITH_OSMESA "Frames through OSMesa (its headers are needed to build)" ON)
if(VBI_WITH_OSMESA)
  if(PkgConfig_FOUND)
    pkg_check_modules(OSMESA QUIET osmesa)
  endif()
  find_path(VBI_OSMESA_INCLUDE_DIR GL/osmesa.h HINTS ${OSMESA_INCLUDE_DIRS})
  find_path(VBI_GLEXT_INCLUDE_DIR GL/glext.h HINTS ${OSMESA_INCLUDE_DIRS})
  if(NOT VBI_OSMESA_INCLUDE_DIR OR NOT VBI_GLEXT_INCLUDE_DIR)
    message(STATUS "vbi: OSMesa headers not found (Debian libosmesa6-dev, libgl-dev): "
      "building without frames (numbers only; the null render backend)")
    set(VBI_WITH_OSMESA OFF)
  endif()
endif()

# oneTBB: cases, realisations and frames spread over the cores (vbi run --jobs N).
find_package(TBB CONFIG QUIET)
vbi_require(TBB_FOUND libtbb-dev "oneTBB")

# OpenMPI is optional: without it vbi runs on one machine (threads, --shard K/N).
option(VBI_WITH_MPI "Spread tasks over MPI ranks (mpirun -np N vbi run ...)" ON)
if(VBI_WITH_MPI)
  find_package(MPI QUIET COMPONENTS C)
  if(NOT MPI_C_FOUND)
    message(STATUS "vbi: MPI not found (Debian libopenmpi-dev); building without MPI")
    set(VBI_WITH_MPI OFF)
  endif()
endif()

find_file(VBI_FONT_FILE DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu NO_DEFAULT_PATH)
vbi_require(VBI_FONT_FILE fonts-dejavu-core "the DejaVu Sans font")

if(VBI_BUILD_TESTS)
  find_package(GTest CONFIG QUIET)
  vbi_require(GTest_FOUND libgtest-dev "GoogleTest")
endif()
if(VBI_BUILD_BENCH)
  find_package(benchmark CONFIG QUIET)
  vbi_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
endif()
