# Tests for src/fem. Closed-form physics is labelled `verification` (a single label:
# vbi_add_test cannot pass a label list through gtest_discover_tests yet).
vbi_add_test(test_fem SOURCES test_model.cpp test_vtk.cpp test_deck_sampler.cpp DEPS vbi::fem LABELS unit)
vbi_add_test(test_fem_verification SOURCES test_static.cpp test_modal.cpp test_modal_slicing.cpp test_modal_cache.cpp
  DEPS vbi::fem vbi::linsolve
  LABELS verification)
