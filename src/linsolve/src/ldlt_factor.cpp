#include "vbi/linsolve/ldlt_factor.h"

#include <cholmod.h>
#include <fmt/format.h>

#include <cassert>
#include <cmath>
#include <vector>

#include "cholmod_session.h"
#include "cholmod_view.h"
#include "vbi/core/error.h"

namespace vbi::linsolve {

struct CholmodLdlt::Impl {
  // Supernodal CHOLMOD is LL^T only; the simplicial up-looking factorization keeps D
  // separate (final_ll = false), which an indefinite K - sigma M needs.
  detail::CholmodSession session{CHOLMOD_SIMPLICIAL, false};
  int n = 0;
  Eigen::Index nnz = -1;
  int negative = 0;
  // The factor P A P^T = L D L^T in compressed columns (unit diagonal of L left out),
  // copied once per factorization for solve_block.
  std::vector<int> perm, colptr, rowidx;
  std::vector<double> lx, d;
  mutable std::vector<double> work;  // n x ncols, row-major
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
  const Eigen::SparseMatrix<double>* A = &A_in;
  if (!A_in.isCompressed()) {
    storage = A_in;
    storage.makeCompressed();
    A = &storage;
  }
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

  const auto* Li = static_cast<const int*>(L->i);
  const auto* Lnz = static_cast<const int*>(L->nz);
  const auto* P = static_cast<const int*>(L->Perm);
  m.perm.resize(static_cast<std::size_t>(m.n));
  m.d.resize(static_cast<std::size_t>(m.n));
  m.colptr.assign(static_cast<std::size_t>(m.n) + 1, 0);
  m.rowidx.clear();
  m.lx.clear();
  for (int j = 0; j < m.n; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    m.perm[uj] = P ? P[j] : j;
    m.d[uj] = Lx[Lp[j]];
    const int end = Lnz ? Lp[j] + Lnz[j] : Lp[j + 1];
    for (int p = Lp[j] + 1; p < end; ++p) {
      m.rowidx.push_back(Li[p]);
      m.lx.push_back(Lx[p]);
    }
    m.colptr[uj + 1] = static_cast<int>(m.rowidx.size());
  }
}

void CholmodLdlt::solve_block(const double* B, double* X, int ncols) const {
  const Impl& m = *impl_;
  if (!m.session.L || m.nnz < 0)
    throw SolverError("solve called before a successful factorization");
  if (ncols <= 0) return;
  const auto n = static_cast<std::size_t>(m.n);
  const auto nc = static_cast<std::size_t>(ncols);
  m.work.resize(n * nc);
  double* y = m.work.data();
  // y = P b, row-major so that one entry of L updates nc contiguous values.
  for (std::size_t k = 0; k < n; ++k) {
    const auto src = static_cast<std::size_t>(m.perm[k]);
    for (std::size_t c = 0; c < nc; ++c) y[k * nc + c] = B[c * n + src];
  }
  // Forward: L z = y, column by column (right-looking).
  for (std::size_t j = 0; j < n; ++j) {
    const double* yj = y + j * nc;
    for (int p = m.colptr[j]; p < m.colptr[j + 1]; ++p) {
      double* yi = y + static_cast<std::size_t>(m.rowidx[static_cast<std::size_t>(p)]) * nc;
      const double l = m.lx[static_cast<std::size_t>(p)];
      for (std::size_t c = 0; c < nc; ++c) yi[c] -= l * yj[c];
    }
  }
  // Diagonal, then backward: L^T x = z (left-looking on the rows of L^T).
  for (std::size_t j = 0; j < n; ++j) {
    const double inv = 1.0 / m.d[j];
    for (std::size_t c = 0; c < nc; ++c) y[j * nc + c] *= inv;
  }
  for (std::size_t j = n; j-- > 0;) {
    double* yj = y + j * nc;
    for (int p = m.colptr[j]; p < m.colptr[j + 1]; ++p) {
      const double* yi = y + static_cast<std::size_t>(m.rowidx[static_cast<std::size_t>(p)]) * nc;
      const double l = m.lx[static_cast<std::size_t>(p)];
      for (std::size_t c = 0; c < nc; ++c) yj[c] -= l * yi[c];
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const auto dst = static_cast<std::size_t>(m.perm[k]);
    for (std::size_t c = 0; c < nc; ++c) X[c * n + dst] = y[k * nc + c];
  }
}

int CholmodLdlt::negative_pivots() const { return impl_->negative; }

void CholmodLdlt::solve(const double* b, double* x) const {
  const Impl& m = *impl_;
  if (!m.session.L || m.nnz < 0)
    throw SolverError("solve called before a successful factorization");
  m.session.solve(b, static_cast<std::size_t>(m.n), 1, x);
}

int CholmodLdlt::rows() const { return impl_->n; }

}  // namespace vbi::linsolve
