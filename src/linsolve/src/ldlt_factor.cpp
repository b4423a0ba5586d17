#include "vbi/linsolve/ldlt_factor.h"

#include <cholmod.h>
#include <fmt/format.h>

#include <cassert>
#include <cmath>

#include "cholmod_session.h"
#include "cholmod_view.h"
#include "vbi/core/error.h"
#include "vbi/linsolve/compressed.h"

namespace vbi::linsolve {

struct CholmodLdlt::Impl {
  // Supernodal CHOLMOD is LL^T only; the simplicial up-looking factorization keeps D
  // separate (final_ll = false), which an indefinite K - sigma M needs.
  detail::CholmodSession session{CHOLMOD_SIMPLICIAL, false};
  int n = 0;
  Eigen::Index nnz = -1;
  int negative = 0;
};

CholmodLdlt::CholmodLdlt() : impl_(std::make_unique<Impl>()) {}
CholmodLdlt::~CholmodLdlt() = default;
CholmodLdlt::CholmodLdlt(CholmodLdlt&&) noexcept = default;
CholmodLdlt& CholmodLdlt::operator=(CholmodLdlt&&) noexcept = default;

void CholmodLdlt::factor(const Eigen::SparseMatrix<double>& A_in) {
  if (A_in.rows() != A_in.cols())
    throw SolverError(
        fmt::format("cannot factor a {} x {} matrix: not square", A_in.rows(), A_in.cols()));
  Eigen::SparseMatrix<double> storage;
  const Eigen::SparseMatrix<double>* A = &compressed(A_in, storage);
  Impl& m = *impl_;
  cholmod_sparse s = detail::cholmod_view(*A);
  cholmod_common& common = m.session.common;
  cholmod_factor*& L = m.session.L;
  if (!L || m.n != A->rows() || m.nnz != A->nonZeros()) {
    m.session.release();
    m.n = static_cast<int>(A->rows());
    m.nnz = -1;
    L = cholmod_analyze(&s, &common);
    if (!L) throw SolverError(fmt::format("CHOLMOD analysis failed (status {})", common.status));
    m.nnz = A->nonZeros();
  }
  const int ok = cholmod_factorize(&s, L, &common);
  if (!ok || common.status < CHOLMOD_OK || common.status == CHOLMOD_NOT_POSDEF || L->minor < L->n ||
      L->is_ll || L->is_super) {
    m.nnz = -1;  // force a fresh analysis next time
    throw SolverError(fmt::format("LDL^T factorization failed (status {}, zero pivot at {} of {})",
                                  common.status, L->minor, m.n));
  }
  // Packed simplicial LDL^T keeps D(j,j) as the first entry of column j.
  const auto* Lp = static_cast<const int*>(L->p);
  const auto* Lx = static_cast<const double*>(L->x);
  int negative = 0;
  for (int j = 0; j < m.n; ++j) {
    const double d = Lx[Lp[j]];
    if (!std::isfinite(d) || d == 0.0) {
      m.nnz = -1;
      throw SolverError(fmt::format("LDL^T factorization: pivot {} of {} is {}", j, m.n, d));
    }
    if (d < 0.0) ++negative;
  }
  m.negative = negative;
}

int CholmodLdlt::negative_pivots() const { return impl_->negative; }

void CholmodLdlt::solve(const double* b, double* x) const {
  const Impl& m = *impl_;
  if (!m.session.L || m.nnz < 0)
    throw SolverError("solve called before a successful factorization");
  m.session.solve(b, static_cast<std::size_t>(m.n), 1, x);
}

void CholmodLdlt::solve(const double* B, int ncol, double* X) const {
  const Impl& m = *impl_;
  if (!m.session.L || m.nnz < 0)
    throw SolverError("solve called before a successful factorization");
  if (ncol <= 0) return;
  m.session.solve(B, static_cast<std::size_t>(m.n), static_cast<std::size_t>(ncol), X);
}

int CholmodLdlt::rows() const { return impl_->n; }

}  // namespace vbi::linsolve
