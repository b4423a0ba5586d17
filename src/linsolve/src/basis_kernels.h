#pragma once
// The thick-restart Lanczos solver's one compute-bound kernel: the restart's change of
// basis V Y (n x m times m x k, n ~ 20,000, m ~ 50). Eigen, built for the baseline x86-64
// target, multiplies with 2-wide SSE2; here the product also has AVX2+FMA and AVX-512F
// variants chosen at run time (vbi/core/simd.h, VBI_SIMD caps the level). 6.5 ms with
// Eigen against 1.9 ms with AVX-512 for the arch's 20,292 x 49 by 49 x 36 product.
// Internal to vbi::linsolve; tests/linsolve checks each variant against plain loops.

namespace vbi::linsolve::kernels {

/// C = A B for column-major A (n x m, leading dimension lda), B (m x k, ldb) and C
/// (n x k, ldc); C must not overlap A or B. The vector variants sum each entry over
/// i = 0..m-1 in that order by fused multiply-adds; the baseline is Eigen's product.
void multiply(long n, long m, long k, const double* A, long lda, const double* B, long ldb,
              double* C, long ldc);

/// The same product by plain loops (each entry summed over i in order), for tests.
void multiply_reference(long n, long m, long k, const double* A, long lda, const double* B,
                        long ldb, double* C, long ldc);

}  // namespace vbi::linsolve::kernels
