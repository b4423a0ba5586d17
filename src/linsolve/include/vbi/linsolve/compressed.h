#pragma once
// The compressed (CSC) form of a sparse matrix, for code that reads its raw outer, inner
// and value arrays (CHOLMOD views of the matrix, the mode cache's hash of K and M).
#include <Eigen/SparseCore>

namespace vbi::linsolve {

/// A itself when it is compressed already (no copy); otherwise a compressed copy of A,
/// kept in `storage`, which must outlive the returned reference.
inline const Eigen::SparseMatrix<double>& compressed(const Eigen::SparseMatrix<double>& A,
                                                     Eigen::SparseMatrix<double>& storage) {
  if (A.isCompressed()) return A;
  storage = A;
  storage.makeCompressed();
  return storage;
}

}  // namespace vbi::linsolve
