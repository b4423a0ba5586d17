#pragma once
// Products with a symmetric sparse matrix (a mass or stiffness matrix) taken row by row:
// the linsolve kernels the Lanczos solver uses, for callers outside it.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace vbi::linsolve {

/// Y = M X for symmetric M, column by column as Eigen's M^T X gives it (each entry summed
/// over M's column in stored order: for the bitwise symmetric matrices vbi assembles, also
/// Eigen's M X bit for bit), four columns per pass over M. Y is resized.
void symmetric_product(const Eigen::SparseMatrix<double>& M,
                       const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& Y);

}  // namespace vbi::linsolve
