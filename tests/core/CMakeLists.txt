vbi_add_test(test_core SOURCES test_atomic_file.cpp test_text.cpp test_output_paths.cpp DEPS vbi::core LABELS unit)
