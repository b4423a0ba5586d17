#pragma once
// Products with a symmetric sparse matrix (a mass or stiffness matrix) taken row by row:
// M^T x on the column-major storage, i.e. each entry summed over M's column in stored order
// from zero, which is Eigen's M^T x bit for bit (and, for the bitwise symmetric matrices vbi
// assembles, Eigen's M x too). The one entry point for the Lanczos solver, the slicer's
// normalisation and the modal post-processing; a matrix that is not compressed goes
// through Eigen's M^T x.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace vbi::linsolve {

/// y = M x (rows() values each; y must not overlap x). Four rows' sums are interleaved.
void symmetric_product(const Eigen::SparseMatrix<double>& M, const double* x, double* y);

/// Y = M X for k columns (column-major, leading dimensions ldx and ldy; Y must not overlap
/// X), four columns per pass over M, each column as symmetric_product gives it.
void symmetric_products(const Eigen::SparseMatrix<double>& M, Eigen::Index k, const double* X,
                        Eigen::Index ldx, double* Y, Eigen::Index ldy);

/// Y = M X for a block of columns (Y is resized).
void symmetric_product(const Eigen::SparseMatrix<double>& M,
                       const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& Y);

}  // namespace vbi::linsolve
