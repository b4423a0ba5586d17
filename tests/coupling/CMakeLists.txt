vbi_add_test(test_coupling SOURCES test_coupling.cpp DEPS vbi::coupling vbi::bridges vbi::simulation LABELS unit)
# The private vector kernels of the modal step (src/coupling/src/modal_kernels.h).
vbi_add_test(test_modal_kernels SOURCES test_modal_kernels.cpp DEPS vbi::coupling LABELS unit)
target_include_directories(test_modal_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src/coupling/src)
vbi_add_simd_levels(test_modal_kernels ModalKernels)
