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

# Sweeps, --shard/merge and mpirun against a serial run (issue 13). The MPI tests are
# compiled in when CMake finds MPI and its launcher (mpirun --oversubscribe -np 3).
vbi_add_test(test_sweep SOURCES test_sweep.cpp DEPS nlohmann_json::nlohmann_json LABELS unit)
add_dependencies(test_sweep vbi)
target_compile_definitions(test_sweep PRIVATE VBI_EXE="$<TARGET_FILE:vbi>"
                                              VBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(VBI_WITH_MPI)
  find_package(MPI COMPONENTS C QUIET)  # as src/cli does: same result, this scope
  if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
    target_compile_definitions(test_sweep PRIVATE VBI_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()
