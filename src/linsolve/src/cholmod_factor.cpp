#include "vbi/linsolve/cholmod_factor.h"

#include <cholmod.h>
#include <fmt/format.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <cassert>

#include "cholmod_session.h"
#include "cholmod_view.h"
#include "vbi/core/error.h"
#include "vbi/linsolve/compressed.h"

namespace vbi::linsolve {

// Up to this many rows a factor is Eigen's simplicial Cholesky (the same AMD fill-reducing
// ordering CHOLMOD uses for such matrices, so the same factor up to round-off) instead of
// CHOLMOD. Why: opening libcholmod with OpenBLAS behind it costs a process ~8 ms of CPU
// (relocations, OpenBLAS buffers and threads), more than factoring and solving a matrix
// of this size takes; the beams of the verification cases (a few hundred DOFs) then run
// without it. Above the limit CHOLMOD's supernodal factor is much the faster. A matrix
// the small path cannot factor goes to CHOLMOD, whose message and failed column stay the
// one report of a matrix that is not positive definite.
constexpr Eigen::Index kSmallLimit = 2000;

struct CholmodFactor::Impl {
  using Small = Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

  // CHOLMOD's session, opened by the first factor() above kSmallLimit (or on failure).
  std::unique_ptr<detail::CholmodSession> session;
  cholmod_factor* L() const { return session ? session->L : nullptr; }

  Small small;
  bool small_factored = false;
  mutable Eigen::VectorXd work;  // the small path's solve workspace (no allocation per solve)

  int n = 0;
  Eigen::Index nnz = -1;
  int failed_column = -1;

  static cholmod_sparse view(const SparseMatrix& A) { return detail::cholmod_view(A); }

  detail::CholmodSession& cholmod() {
    if (!session) session = std::make_unique<detail::CholmodSession>(CHOLMOD_SUPERNODAL, false);
    return *session;
  }

  void release() {
    small_factored = false;
    if (session) session->release();
  }

  void numeric(const SparseMatrix& A) {
    failed_column = -1;
    cholmod_common& common = session->common;
    cholmod_factor* f = session->L;
    cholmod_sparse a = view(A);
    const int ok = cholmod_factorize(&a, f, &common);
    if (common.status == CHOLMOD_NOT_POSDEF || (ok && f->minor < f->n)) {
      const auto* perm = static_cast<const int*>(f->Perm);
      const size_t k = f->minor < f->n ? f->minor : 0;
      failed_column = perm ? perm[k] : static_cast<int>(k);
      throw SolverError(fmt::format(
          "matrix is not positive definite: Cholesky factorization breaks down at column {} "
          "(0-based, of {})",
          failed_column, n));
    }
    if (!ok || common.status < CHOLMOD_OK)
      throw SolverError(fmt::format("CHOLMOD factorization failed (status {})", common.status));
  }

  void factor_cholmod(const SparseMatrix& a) {
    detail::CholmodSession& s = cholmod();
    cholmod_sparse v = view(a);
    s.L = cholmod_analyze(&v, &s.common);
    if (!s.L)
      throw SolverError(fmt::format("CHOLMOD analysis failed (status {})", s.common.status));
    try {
      numeric(a);
    } catch (...) {
      cholmod_free_factor(&s.L, &s.common);
      throw;
    }
  }

  // Small path; false when the matrix is not positive definite (CHOLMOD then reports it).
  bool factor_small(const SparseMatrix& a, bool same_pattern) {
    failed_column = -1;
    if (same_pattern)
      small.factorize(a);
    else
      small.compute(a);
    small_factored = small.info() == Eigen::Success;
    if (small_factored) work.resize(n);
    return small_factored;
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
  m.release();
  m.n = static_cast<int>(a.rows());
  m.nnz = -1;
  if (a.rows() > kSmallLimit || !m.factor_small(a, false)) m.factor_cholmod(a);
  m.nnz = a.nonZeros();
}

void CholmodFactor::refactor(const SparseMatrix& A) {
  Impl& m = *impl_;
  SparseMatrix storage;
  const SparseMatrix& a = compressed(A, storage);
  if (!factored() || a.rows() != m.n || a.cols() != m.n || a.nonZeros() != m.nnz) {
    factor(a);
    return;
  }
  if (m.small_factored) {
    if (!m.factor_small(a, true)) factor(a);  // CHOLMOD names the failing column
    return;
  }
  try {
    m.numeric(a);
  } catch (...) {
    cholmod_free_factor(&m.session->L, &m.session->common);
    throw;
  }
}

void CholmodFactor::solve(const double* b, double* x) const {
  const Impl& m = *impl_;
  if (m.small_factored) {
    // x = P^T L^-T L^-1 P b, the steps of Eigen's SimplicialCholeskyBase::_solve_impl done
    // in the kept workspace, so that a solve in a time loop does not allocate.
    const Eigen::Map<const Eigen::VectorXd> bv(b, m.n);
    Eigen::Map<Eigen::VectorXd> xv(x, m.n);
    m.work.noalias() = m.small.permutationP() * bv;
    m.small.matrixL().solveInPlace(m.work);
    m.small.matrixU().solveInPlace(m.work);
    xv.noalias() = m.small.permutationPinv() * m.work;
    return;
  }
  if (!m.L()) throw SolverError("solve called before a successful factorization");
  m.session->solve(b, static_cast<std::size_t>(m.n), 1, x);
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
  if (!factored()) throw SolverError("solve called before a successful factorization");
  if (B.cols() == 0) return Eigen::MatrixXd(B.rows(), 0);
  Eigen::MatrixXd X(B.rows(), B.cols());
  if (m.small_factored) {
    for (Eigen::Index j = 0; j < B.cols(); ++j) solve(B.col(j).data(), X.col(j).data());
    return X;
  }
  m.session->solve(B.data(), static_cast<std::size_t>(B.rows()), static_cast<std::size_t>(B.cols()),
                   X.data());
  return X;
}

int CholmodFactor::rows() const { return impl_->n; }
bool CholmodFactor::factored() const { return impl_->small_factored || impl_->L() != nullptr; }
int CholmodFactor::failed_column() const { return impl_->failed_column; }

}  // namespace vbi::linsolve
