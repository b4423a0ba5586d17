#pragma once
// Sparse Cholesky through SuiteSparse CHOLMOD (supernodal); the factor is kept
// and reused for any number of right-hand sides. Matrices of up to 2,000 rows are factored
// by Eigen's simplicial Cholesky instead, so that small models never open CHOLMOD
// (src/linsolve/src/cholmod_factor.cpp says why).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace vbi::linsolve {

using SparseMatrix = Eigen::SparseMatrix<double>;

class CholmodFactor {
 public:
  CholmodFactor();
  ~CholmodFactor();
  CholmodFactor(CholmodFactor&&) noexcept;
  CholmodFactor& operator=(CholmodFactor&&) noexcept;

  /// Factors the symmetric positive-definite A (both triangles or lower stored).
  /// Throws vbi::SolverError with the failing column when A is not positive definite.
  void factor(const SparseMatrix& A);
  /// Refactors a matrix with the same sparsity pattern, reusing the symbolic analysis.
  void refactor(const SparseMatrix& A);
  /// Solves A x = b. Solves reuse workspace kept in the object, so one CholmodFactor
  /// must not be used from several threads at once.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  /// Solves A x = b for raw arrays of rows() values (b and x may not alias).
  void solve(const double* b, double* x) const;
  int rows() const;
  bool factored() const;
  /// After factor() threw: the column (original numbering, 0-based) where the
  /// factorization broke down; -1 if none.
  int failed_column() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vbi::linsolve
