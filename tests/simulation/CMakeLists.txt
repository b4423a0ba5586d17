vbi_add_test(test_inputs SOURCES test_vehicle_input.cpp test_road_input.cpp test_scene_input.cpp DEPS vbi::simulation LABELS unit)
vbi_add_test(test_comparison SOURCES test_comparison.cpp DEPS vbi::simulation LABELS unit)
vbi_add_test(test_coupled SOURCES test_coupled.cpp DEPS vbi::simulation vbi::scene LABELS unit)
vbi_add_test(test_verification SOURCES test_verification.cpp DEPS vbi::simulation vbi::fem LABELS verification TIMEOUT 1200)
vbi_add_test(test_arch_truncation SOURCES test_arch_truncation.cpp DEPS vbi::simulation LABELS verification TIMEOUT 1200)
vbi_add_test(test_comfort SOURCES test_comfort.cpp DEPS vbi::simulation LABELS unit)
vbi_add_test(test_accelerating SOURCES test_accelerating.cpp DEPS vbi::simulation fmt::fmt LABELS verification TIMEOUT 600)
vbi_add_test(test_weight_scaling SOURCES test_weight_scaling.cpp DEPS vbi::simulation LABELS unit)
vbi_add_test(test_envelope SOURCES test_envelope.cpp DEPS vbi::simulation vbi::scene LABELS unit)
# The envelope's private float kernel (src/simulation/src/envelope_kernels.h).
vbi_add_test(test_envelope_kernels SOURCES test_envelope_kernels.cpp DEPS vbi::simulation LABELS unit)
target_include_directories(test_envelope_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src/simulation/src)
# The same tests with the narrower kernel variants forced (vbi/core/simd.h), so a machine
# with AVX-512 checks the AVX2 and portable code paths too.
foreach(level avx2 baseline)
  add_test(NAME EnvelopeKernels.AllAtVbiSimd_${level} COMMAND test_envelope_kernels)
  set_tests_properties(EnvelopeKernels.AllAtVbiSimd_${level} PROPERTIES LABELS unit
    ENVIRONMENT "VBI_SIMD=${level}")
endforeach()
vbi_add_test(test_mode_rows SOURCES test_mode_rows.cpp DEPS vbi::simulation vbi::scene LABELS unit)
