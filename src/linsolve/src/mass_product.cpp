#include "vbi/linsolve/mass_product.h"

#include "basis_kernels.h"

namespace vbi::linsolve {

void symmetric_product(const Eigen::SparseMatrix<double>& M, const double* x, double* y) {
  if (!M.isCompressed()) {
    Eigen::Map<Eigen::VectorXd>(y, M.rows()).noalias() =
        M.transpose() * Eigen::Map<const Eigen::VectorXd>(x, M.cols());
    return;
  }
  kernels::symmetric_product(M.rows(), M.outerIndexPtr(), M.innerIndexPtr(), M.valuePtr(), x, y);
}

void symmetric_products(const Eigen::SparseMatrix<double>& M, Eigen::Index k, const double* X,
                        Eigen::Index ldx, double* Y, Eigen::Index ldy) {
  if (!M.isCompressed()) {
    for (Eigen::Index c = 0; c < k; ++c) symmetric_product(M, X + c * ldx, Y + c * ldy);
    return;
  }
  kernels::symmetric_products(M.rows(), k, M.outerIndexPtr(), M.innerIndexPtr(), M.valuePtr(), X,
                              ldx, Y, ldy);
}

void symmetric_product(const Eigen::SparseMatrix<double>& M,
                       const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& Y) {
  Y.resize(M.rows(), X.cols());
  symmetric_products(M, X.cols(), X.data(), X.outerStride(), Y.data(), Y.rows());
}

}  // namespace vbi::linsolve
