#include "vbi/linsolve/mass_product.h"

#include "basis_kernels.h"

namespace vbi::linsolve {

void symmetric_product(const Eigen::SparseMatrix<double>& M,
                       const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& Y) {
  Y.resize(M.rows(), X.cols());
  if (!M.isCompressed() || X.rows() != M.cols()) {
    Y.noalias() = M.transpose() * X;
    return;
  }
  kernels::symmetric_products(M.rows(), X.cols(), M.outerIndexPtr(), M.innerIndexPtr(),
                              M.valuePtr(), X.data(), X.outerStride(), Y.data(), Y.rows());
}

}  // namespace vbi::linsolve
