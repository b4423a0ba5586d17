# Tests for src/vehicle are added here.
vbi_add_test(test_vehicle SOURCES test_vehicle.cpp test_motion.cpp test_builder.cpp DEPS vbi::vehicle LABELS unit)
