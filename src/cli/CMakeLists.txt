# The `vbi` command line: one cmd_NAME.cpp per subcommand, listed in registry.cpp.
add_executable(vbi src/main.cpp src/registry.cpp src/cmd_run.cpp src/cmd_modal.cpp
                   src/cmd_validate.cpp src/cmd_report.cpp src/cmd_export.cpp src/cmd_compare.cpp
                   src/cholmod_on_demand.cpp)
target_include_directories(vbi PRIVATE src)
target_link_libraries(vbi PRIVATE vbi::simulation vbi::media vbi::render vbi::report vbi::core
                                  SuiteSparse::CHOLMOD
                                  CLI11::CLI11 fmt::fmt vbi_options ${CMAKE_DL_LIBS})
# Start-up in milliseconds: libcholmod (and OpenBLAS behind it) is opened on first use by
# src/cholmod_on_demand.cpp, libOSMesa by the render module; --as-needed keeps the linker
# from recording libraries whose every symbol is already defined.
target_link_options(vbi PRIVATE -Wl,--as-needed)
install(TARGETS vbi RUNTIME DESTINATION bin)
