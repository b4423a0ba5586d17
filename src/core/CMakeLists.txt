configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/vbi/core/version.h @ONLY)
vbi_add_module(core
  SOURCES src/error.cpp src/atomic_file.cpp src/progress.cpp src/log.cpp src/data_paths.cpp src/text.cpp
          src/output_paths.cpp src/output_folder.cpp src/threads.cpp src/simd.cpp
  PUBLIC_DEPS fmt::fmt
  PRIVATE_DEPS ${CMAKE_DL_LIBS})
target_include_directories(vbi_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(vbi_core PRIVATE
  VBI_SOURCE_DATA_DIR="${VBI_SOURCE_DATA_DIR}" VBI_INSTALL_DATA_DIR="${VBI_INSTALL_DATA_DIR}"
  VBI_FONT_FILE="${VBI_FONT_FILE}")
