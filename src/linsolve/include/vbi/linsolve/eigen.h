#pragma once
// Generalised symmetric eigenproblem K x = lambda M x, lowest eigenpairs, by
// shift-invert Lanczos with CHOLMOD solving (K - sigma M): Spectra's for a single shift,
// a block thick-restart Lanczos of our own (src/linsolve/src/block_lanczos.h; the
// single-vector one, thick_lanczos.h, when the block is 1 or does not fit) in each window
// of spectrum slicing.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace vbi::linsolve {

struct EigenPairs {
  Eigen::VectorXd values;   ///< ascending
  Eigen::MatrixXd vectors;  ///< M-normalised columns
};

/// The `count` eigenpairs nearest above `shift` (choose shift below the lowest
/// eigenvalue, e.g. slightly negative, so K - shift M is positive definite).
/// Large counts (more than slice_threshold_modes) are handed to sliced_eigenpairs.
EigenPairs lowest_eigenpairs(const Eigen::SparseMatrix<double>& K,
                             const Eigen::SparseMatrix<double>& M, int count, double shift);

/// Work counts of one sliced solve (for benchmarks: how much is done per converged mode).
struct SliceStats {
  int factorizations = 0;      ///< L D L^T factorizations of K - sigma M
  int lanczos_runs = 0;        ///< shift-invert Lanczos runs (windows and their retries)
  long operator_solves = 0;    ///< applications of (K - sigma M)^-1 M inside Lanczos
  int careful_windows = 0;     ///< windows verified by a count at their own cut
  int shift_probes = 0;        ///< of factorizations, shifts moved before their window's Lanczos
  int fresh_starts = 0;        ///< Krylov spaces exhausted, continued from a fresh direction
  int thick_restart_runs = 0;  ///< of lanczos_runs, those by the thick-restart solver
  int block_runs = 0;          ///< of thick_restart_runs, those by the block solver
};

struct SliceOptions {
  int window_modes = 24;            ///< eigenpairs per shift-invert window, >= 8
  int slice_threshold_modes = 100;  ///< lowest_eigenpairs slices above this count, >= 1
  /// An interval holding at least this many eigenvalues (all wanted) is split in two
  /// halves sliced concurrently, in the caller's TBB arena; 0 or less: never split.
  int parallel_min_modes = 150;
  SliceStats* stats = nullptr;  ///< when set, filled with the solve's work counts
  /// Each window by Spectra's implicitly restarted Lanczos (the solver before
  /// sliced-lanczos-3) instead of the thick-restart one: for benchmarks and tests.
  bool spectra_windows = false;
  /// Vectors per block of the thick-restart window solver (block Lanczos: one solve with
  /// several right-hand sides, src/linsolve/src/block_lanczos.h); 1 (the default) is the
  /// single-vector solver. Ignored with spectra_windows. Not the default because on the
  /// arch below 45 Hz a block of b vectors needs more right-hand sides in all (6,300
  /// solves at b = 1, 8,196 at 2, 10,389 at 3, 12,640 at 4: a block Krylov space of the
  /// same size has a lower polynomial degree), which ate the cheaper multi-column solves
  /// and the matrix-matrix re-orthogonalisation (bench_fem BM_ArchLanczosBlock: 12.7, 15.4
  /// and 21.5 CPU-s for b = 1, 2, 4).
  int lanczos_block = 1;
};

/// Spectrum slicing: the lowest `max_count` (>= 1) eigenpairs with lower < lambda < upper
/// (upper may be +infinity). Each window factors K - sigma M = L D L^T at its own shift
/// and runs shift-invert Lanczos there; the windows are cut in spectral gaps, and the
/// pairs found between two factored points (shifts, or a cut where a window needs its own
/// count) are checked against the Sturm counts there (negative pivots of D), so no mode is
/// lost or repeated. K - lower M and K - upper M must be nonsingular.
EigenPairs sliced_eigenpairs(const Eigen::SparseMatrix<double>& K,
                             const Eigen::SparseMatrix<double>& M, double lower, double upper,
                             int max_count, const SliceOptions& options = {});

/// The single-shift path of lowest_eigenpairs, never sliced (reference and benchmarks).
EigenPairs single_shift_eigenpairs(const Eigen::SparseMatrix<double>& K,
                                   const Eigen::SparseMatrix<double>& M, int count, double shift);

}  // namespace vbi::linsolve
