#pragma once
// The envelope's hot loop: the deck line's station rows against a block of buffered
// states, in single precision (as DeckLine stores them), compiled for AVX-512F, for
// AVX2+FMA and for baseline x86-64, chosen once at run time by the CPU's features. Eigen's
// own product is compiled for the baseline only (SSE2: four floats, no FMA), so it ran at a
// quarter of the machine's width. Summation order differs between the variants and from
// Eigen's, by float round-off only. Beside it, the probes' products with every step's state
// (probe_products), in double precision, with the same three variants.
namespace vbi::simulation::kernels {

/// out[j ldo + i] = sum_{m < n} R[i ldr + m] Q[j ldq + m] for i < rows, j < cols (R and Q
/// column-major, float; out column-major, double). `zeros` holds n zeros (pads the last
/// tile of four rows or columns).
void rows_dot_columns(int n, int rows, const float* R, long ldr, int cols, const float* Q, long ldq,
                      const float* zeros, double* out, long ldo);

/// Whether station_extremes reproduces rows_dot_columns bit for bit at the process's SIMD
/// level (AVX-512F: its order of sums has a closed description) and is the faster for `n`
/// modes. With few modes the 4 x 4 tiles spend most of their time reducing sixteen
/// accumulators across lanes (24 modes: two FMAs per accumulator, then sixteen adds);
/// stations side by side in the lanes need no reduction across lanes.
bool stations_kernel_applies(int n);

/// The sums of rows_dot_columns at the AVX-512F level, bit for bit, folded into extremes
/// over the columns: for i < rows, lo[i] = min(lo[i], s_ij), hi[i] = max(hi[i], s_ij),
/// abs[i] = max(abs[i], |s_ij|) over j < cols. The rows are stored transposed:
/// Rt[m ldt + i] = R[i ldr + m], ldt a multiple of 16 and >= rows, Rt zero for
/// rows <= i < ldt. Lane l of the tile kernel sums the modes m = l mod 16 by FMA from zero,
/// and the tile adds the lane pairs (l, l + 8) in order of l to a zero; here each station
/// does the same in its own register lane. Without AVX-512F a scalar loop (std::fma) gives
/// the same numbers, slowly (the tests use it).
void station_extremes(int n, int rows, const float* Rt, long ldt, int cols, const float* Q,
                      long ldq, float* lo, float* hi, float* abs);

/// wd[p], wv[p], wa[p] = R_p . d, R_p . v, R_p . a for the p < probes columns R_p of R
/// (column-major, n rows, leading dimension ldr), in double precision: a probe's deflection,
/// velocity and acceleration of one step in one pass over its row. Eigen's product for this
/// shape (a few columns, compiled for SSE2) took 6.6 % of a warm default study's samples.
/// The AVX-512F and AVX2 variants sum in eight and four lanes, the baseline in mode order, so
/// the three differ by round-off.
void probe_products(int n, int probes, const double* R, long ldr, const double* d, const double* v,
                    const double* a, double* wd, double* wv, double* wa);

}  // namespace vbi::simulation::kernels
