#include "vbi/linsolve/cholmod_factor.h"

#include <cholmod.h>
#include <fmt/format.h>

#include <cassert>

#include "cholmod_session.h"
#include "cholmod_view.h"
#include "vbi/core/error.h"
#include "vbi/linsolve/compressed.h"

namespace vbi::linsolve {

struct CholmodFactor::Impl {
  detail::CholmodSession session{CHOLMOD_SUPERNODAL, false};
  cholmod_common& common = session.common;
  cholmod_factor*& L = session.L;
  int n = 0;
  Eigen::Index nnz = -1;
  int failed_column = -1;

  static cholmod_sparse view(const SparseMatrix& A) { return detail::cholmod_view(A); }

  void numeric(const SparseMatrix& A) {
    failed_column = -1;
    cholmod_sparse a = view(A);
    const int ok = cholmod_factorize(&a, L, &common);
    if (common.status == CHOLMOD_NOT_POSDEF || (ok && L->minor < L->n)) {
      const auto* perm = static_cast<const int*>(L->Perm);
      const size_t k = L->minor < L->n ? L->minor : 0;
      failed_column = perm ? perm[k] : static_cast<int>(k);
      throw SolverError(fmt::format(
          "matrix is not positive definite: Cholesky factorization breaks down at column {} "
          "(0-based, of {})",
          failed_column, n));
    }
    if (!ok || common.status < CHOLMOD_OK)
      throw SolverError(fmt::format("CHOLMOD factorization failed (status {})", common.status));
  }
};

CholmodFactor::CholmodFactor() : impl_(std::make_unique<Impl>()) {}
CholmodFactor::~CholmodFactor() = default;
CholmodFactor::CholmodFactor(CholmodFactor&&) noexcept = default;
CholmodFactor& CholmodFactor::operator=(CholmodFactor&&) noexcept = default;

void CholmodFactor::factor(const SparseMatrix& A) {
  if (A.rows() != A.cols())
    throw SolverError(
        fmt::format("cannot factor a {} x {} matrix: not square", A.rows(), A.cols()));
  SparseMatrix storage;
  const SparseMatrix& a = compressed(A, storage);
  Impl& m = *impl_;
  m.session.release();
  m.n = static_cast<int>(a.rows());
  m.nnz = -1;
  cholmod_sparse view = Impl::view(a);
  m.L = cholmod_analyze(&view, &m.common);
  if (!m.L) throw SolverError(fmt::format("CHOLMOD analysis failed (status {})", m.common.status));
  try {
    m.numeric(a);
  } catch (...) {
    cholmod_free_factor(&m.L, &m.common);
    throw;
  }
  m.nnz = a.nonZeros();
}

void CholmodFactor::refactor(const SparseMatrix& A) {
  Impl& m = *impl_;
  SparseMatrix storage;
  const SparseMatrix& a = compressed(A, storage);
  if (!m.L || a.rows() != m.n || a.cols() != m.n || a.nonZeros() != m.nnz) {
    factor(a);
    return;
  }
  try {
    m.numeric(a);
  } catch (...) {
    cholmod_free_factor(&m.L, &m.common);
    throw;
  }
}

void CholmodFactor::solve(const double* b, double* x) const {
  const Impl& m = *impl_;
  if (!m.L) throw SolverError("solve called before a successful factorization");
  m.session.solve(b, static_cast<std::size_t>(m.n), 1, x);
}

Eigen::VectorXd CholmodFactor::solve(const Eigen::VectorXd& b) const {
  if (b.size() != impl_->n)
    throw SolverError(fmt::format("right-hand side has {} rows, matrix {}", b.size(), impl_->n));
  Eigen::VectorXd x(b.size());
  solve(b.data(), x.data());
  return x;
}

Eigen::MatrixXd CholmodFactor::solve(const Eigen::MatrixXd& B) const {
  const Impl& m = *impl_;
  if (B.rows() != m.n)
    throw SolverError(fmt::format("right-hand side has {} rows, matrix {}", B.rows(), m.n));
  if (!m.L) throw SolverError("solve called before a successful factorization");
  if (B.cols() == 0) return Eigen::MatrixXd(B.rows(), 0);
  Eigen::MatrixXd X(B.rows(), B.cols());
  m.session.solve(B.data(), static_cast<std::size_t>(B.rows()), static_cast<std::size_t>(B.cols()),
                  X.data());
  return X;
}

int CholmodFactor::rows() const { return impl_->n; }
bool CholmodFactor::factored() const { return impl_->L != nullptr; }
int CholmodFactor::failed_column() const { return impl_->failed_column; }

}  // namespace vbi::linsolve
