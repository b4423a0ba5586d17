#pragma once
// Thick-restart Lanczos for the shift-inverted pencil: the eigenvalues theta of
// C = (K - sigma M)^-1 M largest in magnitude, in the M-inner product, where C is
// self-adjoint. Internal to vbi::linsolve (the spectrum slicer's window solver).
//
// The method is Wu and Simon's thick restart (K. Wu, H. Simon, "Thick-restart Lanczos
// method for large symmetric eigenvalue problems", SIAM J. Matrix Anal. Appl. 22 (2000)
// 602-616): after m steps the wanted Ritz vectors are kept as they are (no implicit QR
// shifts) and the Lanczos recurrence continues from the last residual, with the projected
// matrix an arrowhead. Two things make a step cheap here:
// - the basis V is kept together with Z = M V, so C v_j = (K - sigma M)^-1 z_j needs no
//   mass product, the M-inner products with the basis are plain products with Z, and
//   the one mass product per step is M f for the norm of the new residual f (which is
//   also the next column of Z);
// - full re-orthogonalisation is one pass of classical Gram-Schmidt against the whole
//   basis (two matrix-vector products with V and Z) after the three-term (or arrowhead)
//   recurrence has removed the large components; a second pass is made only when the
//   first removed more than the rest (the "twice is enough" test of Daniel, Gragg,
//   Kaufman and Stewart, Math. Comp. 30 (1976) 772-795, with eta = 1/sqrt 2).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

namespace vbi::linsolve::detail {

struct LanczosResult {
  Eigen::VectorXd theta;    ///< converged Ritz values of C, largest magnitude first
  Eigen::MatrixXd vectors;  ///< their Ritz vectors, M-orthonormal
  long operations = 0;      ///< applications of (K - sigma M)^-1
  int fresh_starts = 0;     ///< invariant subspaces met, continued from a fresh direction
  bool converged = false;
};

/// `solve(x, y)`: y = (K - sigma M)^-1 x for raw arrays of M.rows() values.
/// `deflate` (may be null): M-orthonormal columns to stay M-orthogonal to; their
/// directions are projected out of every Krylov vector. The `nev` Ritz pairs of largest
/// |theta| are converged when beta |y_m| < tol max(eps^(2/3), |theta|), the criterion of
/// Spectra and ARPACK (so the accuracy is that of the solver this one replaces).
LanczosResult thick_restart_lanczos(const std::function<void(const double*, double*)>& solve,
                                    const Eigen::SparseMatrix<double>& M,
                                    const Eigen::MatrixXd* deflate, int nev, int ncv, double tol,
                                    int max_restarts);

}  // namespace vbi::linsolve::detail
