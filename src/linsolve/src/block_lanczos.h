#pragma once
// Block thick-restart Lanczos for the shift-inverted pencil: the same problem as
// thick_lanczos.h (the eigenvalues theta of C = (K - sigma M)^-1 M largest in magnitude,
// in the M-inner product), with the Krylov space grown by blocks of b vectors. Internal to
// vbi::linsolve (the spectrum slicer's window solver).
//
// Why blocks: the two costs of a window are the triangular solves with L D L^T and the
// full re-orthogonalisation against the basis, and both are bound by memory traffic. A
// solve of b right-hand sides sweeps L once for all of them (CHOLMOD's simplicial solves
// take up to four columns per sweep), and re-orthogonalising b vectors at once reads the
// basis once (a matrix-matrix product instead of b matrix-vector products). On the arch one
// solve costs 0.73 ms, four at once 1.43 ms (bench_fem BM_ArchShiftedLdlt/1 and /5).
//
// The method: block Lanczos (Golub and Underwood, "The block Lanczos method for computing
// eigenvalues", Mathematical Software III, 1977, 361-377; Grimes, Lewis and Simon, "A
// shifted block Lanczos algorithm for solving sparse symmetric generalized eigenproblems",
// SIAM J. Matrix Anal. Appl. 15 (1994) 228-272, for the shift-invert M-inner-product form)
// with full re-orthogonalisation, restarted thick as in Wu and Simon's scheme
// (thick_lanczos.h): the kept Ritz vectors and the last residual block start the next
// cycle, the projected matrix then being diagonal plus a b-row arrowhead. C V_m = V_m H_m
// + Q R E_m^T, so the residual of the Ritz pair (theta, V y) has M-norm |R y_last|, with
// y_last the last b components of y (the block form of beta |y_m|).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

#include "thick_lanczos.h"

namespace vbi::linsolve::detail {

/// `solve(X, ncol, Y)`: Y = (K - sigma M)^-1 X for column-major M.rows() x ncol blocks.
using BlockSolve = std::function<void(const double*, int, double*)>;

/// As thick_restart_lanczos, with blocks of `block` (>= 1) vectors; `ncv` is rounded up to
/// a multiple of the block. Not converged (converged false) also when the basis cannot be
/// built (nev + 2 block > the basis size, or more than the problem's dimension): callers
/// then use the single-vector solver.
LanczosResult block_thick_restart_lanczos(const BlockSolve& solve,
                                          const Eigen::SparseMatrix<double>& M,
                                          const Eigen::MatrixXd* deflate, int nev, int ncv,
                                          int block, double tol, int max_restarts);

}  // namespace vbi::linsolve::detail
