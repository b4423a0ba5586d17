#pragma once
// Block shift-invert Lanczos with thick restarts, one spectrum-slicing window at a time.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "vbi/linsolve/ldlt_factor.h"

namespace vbi::linsolve::detail {

struct NearestPairs {
  Eigen::VectorXd values;   ///< eigenvalues lambda, ascending
  Eigen::MatrixXd vectors;  ///< M-orthonormal columns
};

/// The `nev` eigenpairs of K x = lambda M x nearest `sigma`, with `factor` holding
/// K - sigma M = L D L^T. If `deflate` (M-orthonormal columns) is given, only the part
/// of the spectrum M-orthogonal to it is searched. Converged means
/// ||S y - theta y||_M <= tol |theta| for S = (K - sigma M)^-1 M. Returns false when
/// `max_restarts` restarts do not converge. The start block comes from a fixed seed,
/// so the result depends on the input alone.
bool nearest_pairs(const Eigen::SparseMatrix<double>& M, const CholmodLdlt& factor, double sigma,
                   int nev, const Eigen::MatrixXd* deflate, double tol, int max_restarts,
                   NearestPairs& out);

}  // namespace vbi::linsolve::detail
