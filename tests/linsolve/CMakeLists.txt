# Tests for src/linsolve.
vbi_add_test(test_linsolve SOURCES test_linsolve.cpp DEPS vbi::linsolve vbi::core LABELS unit)
# The private basis product of the thick-restart Lanczos (src/linsolve/src/basis_kernels.h).
vbi_add_test(test_basis_kernels SOURCES test_basis_kernels.cpp DEPS vbi::linsolve vbi::core LABELS unit)
target_include_directories(test_basis_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src/linsolve/src)
vbi_add_simd_levels(test_basis_kernels BasisKernels)
