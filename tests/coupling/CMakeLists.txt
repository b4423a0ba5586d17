vbi_add_test(test_coupling SOURCES test_coupling.cpp DEPS vbi::coupling vbi::bridges vbi::simulation LABELS unit)
# The private vector kernels of the modal step (src/coupling/src/modal_kernels.h).
vbi_add_test(test_modal_kernels SOURCES test_modal_kernels.cpp DEPS vbi::coupling LABELS unit)
target_include_directories(test_modal_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src/coupling/src)
# The same tests with the narrower kernel variants forced (vbi/core/simd.h), so a machine
# with AVX-512 checks the AVX2 and portable code paths too.
foreach(level avx2 baseline)
  add_test(NAME ModalKernels.AllAtVbiSimd_${level} COMMAND test_modal_kernels)
  set_tests_properties(ModalKernels.AllAtVbiSimd_${level} PROPERTIES LABELS unit
    ENVIRONMENT "VBI_SIMD=${level}")
endforeach()
