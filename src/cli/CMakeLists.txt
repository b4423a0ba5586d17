# The `vbi` command line: one cmd_NAME.cpp per subcommand, listed in registry.cpp.
add_executable(vbi src/main.cpp src/registry.cpp src/cmd_run.cpp src/cmd_modal.cpp
                   src/cmd_validate.cpp src/cmd_report.cpp)
target_include_directories(vbi PRIVATE src)
target_link_libraries(vbi PRIVATE vbi::simulation vbi::media vbi::report vbi::core CLI11::CLI11 fmt::fmt vbi_options)
install(TARGETS vbi RUNTIME DESTINATION bin)
