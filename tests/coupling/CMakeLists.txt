vbi_add_test(test_coupling SOURCES test_coupling.cpp DEPS vbi::coupling vbi::bridges vbi::simulation LABELS unit)
