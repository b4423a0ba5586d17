#pragma once
// Sparse symmetric indefinite L D L^T (CHOLMOD simplicial, no pivoting) with the
// inertia count used for Sturm-sequence checks in spectrum slicing.
#include <Eigen/SparseCore>
#include <memory>

namespace vbi::linsolve {

class CholmodLdlt {
 public:
  CholmodLdlt();
  ~CholmodLdlt();
  CholmodLdlt(CholmodLdlt&&) noexcept;
  CholmodLdlt& operator=(CholmodLdlt&&) noexcept;

  /// Factors the symmetric (possibly indefinite) A = L D L^T, lower triangle read. The
  /// symbolic analysis is reused while size and stored-entry count stay the same.
  /// Throws vbi::SolverError on a zero pivot (A singular, or in need of pivoting).
  void factor(const Eigen::SparseMatrix<double>& A);
  /// Negative entries of D: by Sylvester's law of inertia the number of negative
  /// eigenvalues of A (Parlett, The Symmetric Eigenvalue Problem, 1998, sec. 3.3).
  int negative_pivots() const;
  /// Solves A x = b for raw arrays of rows() values (b and x may not alias). Not
  /// thread-safe: the solve workspace lives in the object.
  void solve(const double* b, double* x) const;
  /// Solves A X = B for the column-major rows() x ncol blocks B and X (no aliasing). The
  /// simplicial triangular solves of CHOLMOD take up to four columns per sweep through L
  /// (t_cholmod_lsolve.c), so a block of columns costs little more than one column.
  void solve(const double* B, int ncol, double* X) const;
  int rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vbi::linsolve
