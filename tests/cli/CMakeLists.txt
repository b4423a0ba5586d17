# Runs the real `vbi` executable: exit codes, messages and the files of the results contract.
vbi_add_test(test_cli SOURCES test_cli.cpp DEPS vbi::core nlohmann_json::nlohmann_json LABELS unit)
add_dependencies(test_cli vbi)
target_compile_definitions(test_cli PRIVATE VBI_EXE="$<TARGET_FILE:vbi>")

# --jobs 1 and --jobs 2 give byte-identical results (issue 11, "same answers").
vbi_add_test(test_jobs SOURCES test_jobs.cpp DEPS nlohmann_json::nlohmann_json LABELS unit)
add_dependencies(test_jobs vbi)
target_compile_definitions(test_jobs PRIVATE VBI_EXE="$<TARGET_FILE:vbi>")

# What the executable loads at start, and runs on a machine without Mesa (issue 11, start-up).
vbi_add_test(test_startup SOURCES test_startup.cpp LABELS unit)
add_dependencies(test_startup vbi)
target_compile_definitions(test_startup PRIVATE VBI_EXE="$<TARGET_FILE:vbi>")
