#pragma once
// Generalised symmetric eigenproblem K x = lambda M x, lowest eigenpairs, by
// shift-invert Lanczos with CHOLMOD solving (K - sigma M): Spectra's for a single shift,
// a thick-restart Lanczos of our own (src/linsolve/src/thick_lanczos.h) in each window of
// spectrum slicing.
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
