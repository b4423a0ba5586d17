#pragma once
// The envelope's one hot loop: the deck line's station rows against a block of buffered
// states, in single precision (as DeckLine stores them), compiled for AVX-512F, for
// AVX2+FMA and for baseline x86-64, chosen once at run time by the CPU's features. Eigen's
// own product is compiled for the baseline only (SSE2: four floats, no FMA), so it ran at a
// quarter of the machine's width. Summation order differs between the variants and from
// Eigen's, by float round-off only.
namespace vbi::simulation::kernels {

/// out[j ldo + i] = sum_{m < n} R[i ldr + m] Q[j ldq + m] for i < rows, j < cols (R and Q
/// column-major, float; out column-major, double). `zeros` holds n zeros (pads the last
/// tile of four rows or columns).
void rows_dot_columns(int n, int rows, const float* R, long ldr, int cols, const float* Q, long ldq,
                      const float* zeros, double* out, long ldo);

}  // namespace vbi::simulation::kernels
