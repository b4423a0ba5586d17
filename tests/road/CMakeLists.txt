# Tests for src/road are added here.
vbi_add_test(test_road SOURCES test_road.cpp test_sampled.cpp test_profile_cache.cpp DEPS vbi::road LABELS unit verification)
