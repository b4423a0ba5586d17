#pragma once
// The thick-restart Lanczos solver's kernels. The compute-bound one: the restart's change of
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

// The Lanczos step's Gram-Schmidt pass, c = Z^T w then w -= V c over the basis's first k
// columns (n ~ 20,000, k ~ 30 on the arch). Eigen's column-major product walks V a few
// rows at a time across all k columns, k streams at once; when a sparse solve has just
// pushed V out of the caches this ran at about 0.25 ms a pass against 0.1 ms for four
// whole columns at a time (standalone loop, two threads, 16 MB streamed between passes;
// 22 % of a cold modal phase's samples were Eigen's two products). Both kernels take the
// columns four at a time over the full length.

/// y = A^T x for column-major A (n x k, leading dimension lda). The vector variants (AVX2,
/// AVX-512F) give the same bits: each y_j is the sum of eight lanes (lane l over the rows
/// i = l mod 8 of the first n - n mod 8, in order, by fused multiply-adds), added lane 0
/// to 7, then the last n mod 8 terms in order. The baseline is Eigen's product.
void transpose_product(long n, long k, const double* A, long lda, const double* x, double* y);

/// w -= A c for column-major A (n x k, leading dimension lda): every w_i by one fused
/// multiply-subtract per column, columns in order, in both vector variants (so the same
/// bits); the baseline is Eigen's product.
void subtract_product(long n, long k, const double* A, long lda, const double* c, double* w);

/// Plain loops with the vector variants' order of operations, for tests.
void transpose_product_reference(long n, long k, const double* A, long lda, const double* x,
                                 double* y);
void subtract_product_reference(long n, long k, const double* A, long lda, const double* c,
                                double* w);

// The Lanczos step's mass products y = M x (M symmetric, compressed column storage, so
// column i is row i). Eigen's row-wise product sums each row in one chain of dependent
// additions, about 6 terms for the arch's consistent mass; the two product loops were 57 %
// of the Lanczos routine's own time (perf), with the restart's M V for the kept vectors.

/// y_i = sum over column i's entries p of value[p] x[inner[p]], in stored order from zero:
/// Eigen's M^T x bit for bit. Four rows' chains are interleaved.
void symmetric_product(long n, const int* outer, const int* inner, const double* value,
                       const double* x, double* y);

/// The same for k columns (column-major X, Y with leading dimensions ldx, ldy; Y must not
/// overlap X), four columns' chains at a time over each row's entries.
void symmetric_products(long n, long k, const int* outer, const int* inner, const double* value,
                        const double* X, long ldx, double* Y, long ldy);

}  // namespace vbi::linsolve::kernels
