#include "thick_lanczos.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "basis_kernels.h"
#include "vbi/linsolve/mass_product.h"

namespace vbi::linsolve::detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

/// The Krylov basis V, Z = M V and the projected matrix H = V^T M C V (symmetric).
class Basis {
 public:
  Basis(const std::function<void(const double*, double*)>& solve, const SpMat& M,
        const Eigen::MatrixXd* deflate, Eigen::Index m)
      : solve_(solve), M_(M), D_(deflate != nullptr && deflate->cols() > 0 ? deflate : nullptr) {
    const Eigen::Index n = M.rows();
    V_.resize(n, m);
    Z_.resize(n, m);
    H_ = Eigen::MatrixXd::Zero(m, m);
    c_.resize(m);
    f_.resize(n);
    zf_.resize(n);
    w_.resize(n);
    if (D_ != nullptr) MD_ = M_.transpose() * *D_;  // M symmetric: row-wise product
  }

  Eigen::MatrixXd& V() { return V_; }
  Eigen::MatrixXd& Z() { return Z_; }
  Eigen::MatrixXd& H() { return H_; }
  const SpMat& M() const { return M_; }

  /// y = M x (M symmetric: column i is row i), bit for bit Eigen's M^T x.
  void mass(const double* x, double* y) const { symmetric_product(M_, x, y); }
  /// Y = M X for k columns (leading dimensions ldx, ldy), each as mass() gives it.
  void masses(Eigen::Index k, const double* X, Eigen::Index ldx, double* Y,
              Eigen::Index ldy) const {
    symmetric_products(M_, k, X, ldx, Y, ldy);
  }
  double beta() const { return beta_; }
  long operations() const { return operations_; }
  int fresh_starts() const { return fresh_starts_; }

  /// f = C x, then projected M-orthogonal to the deflated columns.
  void apply(const double* x, Eigen::VectorXd& y) {
    solve_(x, y.data());
    ++operations_;
    if (D_ != nullptr) y.noalias() -= *D_ * (MD_.transpose() * y);
  }

  /// A fresh direction M-orthogonal to the first j basis vectors (start, or after an
  /// invariant subspace was found): a fixed pseudo-random vector r, then C r,
  /// which puts it in the range of C (ARPACK does the same for its generalised modes, so a
  /// singular M contributes nothing), then orthogonalised. Returns false when nothing of
  /// it is left (the whole space is spanned).
  bool fresh_residual(Eigen::Index j) {
    std::uint64_t s = 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(j) * 0xBF58476D1CE4E5B9ull;
    Eigen::VectorXd r(M_.rows());
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      // splitmix64 (Steele, Lea, Flood, OOPSLA 2014): deterministic on every platform.
      s += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = s;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      r[i] = static_cast<double>(z >> 11) * 0x1.0p-53 - 0.5;
    }
    Eigen::VectorXd mr(r.size());
    mass(r.data(), mr.data());
    apply(mr.data(), f_);  // C r = (K - sigma M)^-1 M r
    mass(f_.data(), zf_.data());
    const double before2 = f_.dot(zf_);
    for (int pass = 0; pass < 2 && j > 0; ++pass) gram_schmidt_pass(j, f_);
    mass(f_.data(), zf_.data());
    const double after2 = f_.dot(zf_);
    // Nothing left but round-off of what the basis already spans.
    return before2 > 0.0 && after2 > 1e-20 * before2;
  }

  /// One pass of classical Gram-Schmidt in the M-inner product against the first k basis
  /// vectors: c = Z^T x, x -= V c. Returns c (valid until the next pass).
  Eigen::VectorBlock<Eigen::VectorXd> gram_schmidt_pass(Eigen::Index k, Eigen::VectorXd& x) {
    const Eigen::Index n = V_.rows();
    kernels::transpose_product(n, k, Z_.data(), n, x.data(), c_.data());
    kernels::subtract_product(n, k, V_.data(), n, c_.data(), x.data());
    return c_.head(k);
  }

  /// Sets column j of V and Z from the residual f (normalised by its M-norm).
  void take_residual(Eigen::Index j) {
    mass(f_.data(), zf_.data());
    beta_ = std::sqrt(std::max(f_.dot(zf_), 0.0));
    V_.col(j) = f_ / beta_;
    Z_.col(j) = zf_ / beta_;
  }

  /// Lanczos step j (column j of V and Z is set). Right after a restart (j = from > 0)
  /// H holds the arrowhead part of column j, the coupling with the kept Ritz vectors;
  /// otherwise H(j-1, j) = beta_{j-1}. On return f_, zf_ hold the residual, beta() its
  /// M-norm, and column j + 1 (if any) is set. Returns false if the space was exhausted.
  bool step(Eigen::Index j, Eigen::Index from) {
    const Eigen::Index m = V_.cols();
    apply(Z_.col(j).data(), w_);
    // The recurrence's known components: the arrowhead right after a restart (from > 0),
    // else beta_{j-1} v_{j-1}; then alpha_j v_j.
    const Eigen::Index n = V_.rows();
    if (j == from && from > 0)
      kernels::subtract_product(n, from, V_.data(), n, H_.col(j).data(), w_.data());
    else if (j > 0)
      w_ -= H_(j - 1, j) * V_.col(j - 1);
    const double alpha = Z_.col(j).dot(w_);
    w_ -= alpha * V_.col(j);
    H_(j, j) = alpha;
    // Full re-orthogonalisation by classical Gram-Schmidt in the M-inner product.
    double scale2 = alpha * alpha + H_.col(j).head(j).squaredNorm();
    for (int pass = 0; pass < 2; ++pass) {
      const auto c = gram_schmidt_pass(j + 1, w_);
      H_.col(j).head(j + 1) += c;
      mass(w_.data(), zf_.data());
      const double b2 = std::max(w_.dot(zf_), 0.0);
      scale2 += c.squaredNorm();
      // Twice is enough: a pass that removed less than what is left needs no second.
      if (c.squaredNorm() <= b2) break;
    }
    H_.row(j).head(j + 1) = H_.col(j).head(j + 1).transpose();
    f_.swap(w_);
    const double b2 = std::max(f_.dot(zf_), 0.0);
    beta_ = std::sqrt(b2);
    // An invariant subspace (beta at round-off level against the step's size): the
    // recurrence restarts from a fresh direction, with a zero coupling.
    const bool invariant = beta_ <= 1e-13 * std::sqrt(scale2 + b2);
    if (invariant) {
      if (j + 1 == m) {
        beta_ = 0.0;
        return true;
      }
      if (!fresh_residual(j + 1)) return false;
      take_residual(j + 1);
      beta_ = 0.0;
      ++fresh_starts_;
    } else if (j + 1 < m) {
      V_.col(j + 1) = f_ / beta_;
      Z_.col(j + 1) = zf_ / beta_;
    }
    if (j + 1 < m) H_(j, j + 1) = H_(j + 1, j) = beta_;
    return true;
  }

  /// After a restart keeping k Ritz vectors: column k continues from the residual, or
  /// from a fresh direction when the residual vanished (then with zero coupling, the
  /// caller's arrowhead being beta() times the Ritz vectors' last components).
  bool continue_from_residual(Eigen::Index k) {
    if (beta_ > 0.0) {
      V_.col(k) = f_ / beta_;
      Z_.col(k) = zf_ / beta_;
      return true;
    }
    if (!fresh_residual(k)) return false;
    take_residual(k);
    beta_ = 0.0;
    ++fresh_starts_;
    return true;
  }

 private:
  const std::function<void(const double*, double*)>& solve_;
  const SpMat& M_;
  const Eigen::MatrixXd* D_;
  Eigen::MatrixXd MD_;
  Eigen::MatrixXd V_, Z_, H_;
  Eigen::VectorXd f_, zf_, w_;
  Eigen::VectorXd c_;  ///< a Gram-Schmidt pass's coefficients
  double beta_ = 0.0;
  long operations_ = 0;
  int fresh_starts_ = 0;
};

}  // namespace

LanczosResult thick_restart_lanczos(const std::function<void(const double*, double*)>& solve,
                                    const SpMat& M, const Eigen::MatrixXd* deflate, int nev,
                                    int ncv, double tol, int max_restarts) {
  const Eigen::Index n = M.rows();
  const Eigen::Index m = std::min<Eigen::Index>(ncv, n);
  LanczosResult out;
  if (nev < 1 || nev >= m) return out;
  Basis basis(solve, M, deflate, m);
  if (!basis.fresh_residual(0)) return out;
  basis.take_residual(0);
  const double eps23 = std::pow(std::numeric_limits<double>::epsilon(), 2.0 / 3.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  std::vector<Eigen::Index> order;
  int nconv = 0;
  double beta = 0.0;
  // The Ritz pairs of the first `cols` basis vectors; true when the nev wanted converged.
  auto analyse = [&](Eigen::Index cols, bool spanned) {
    es.compute(basis.H().topLeftCorner(cols, cols));
    const Eigen::VectorXd& theta = es.eigenvalues();
    const Eigen::MatrixXd& Y = es.eigenvectors();
    order.resize(static_cast<size_t>(cols));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    // Largest |theta| first (nearest to the shift); ties by index, so deterministic.
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return std::abs(theta[a]) > std::abs(theta[b]);
    });
    beta = spanned ? 0.0 : basis.beta();
    nconv = 0;
    for (int i = 0; i < nev && i < cols; ++i) {
      const Eigen::Index r = order[static_cast<size_t>(i)];
      nconv += beta * std::abs(Y(cols - 1, r)) < tol * std::max(eps23, std::abs(theta[r])) ? 1 : 0;
    }
    if (nconv < nev) return false;
    out.theta.resize(nev);
    Eigen::MatrixXd Ynev(cols, nev);
    for (int i = 0; i < nev; ++i) {
      out.theta[i] = theta[order[static_cast<size_t>(i)]];
      Ynev.col(i) = Y.col(order[static_cast<size_t>(i)]);
    }
    out.vectors.resize(basis.V().rows(), nev);
    kernels::multiply(basis.V().rows(), cols, nev, basis.V().data(), basis.V().rows(), Ynev.data(),
                      cols, out.vectors.data(), out.vectors.rows());
    out.converged = true;
    out.operations = basis.operations();
    return true;
  };
  Eigen::Index from = 0;
  for (int it = 0; it < max_restarts; ++it) {
    for (Eigen::Index j = from; j < m; ++j) {
      const bool spanned = !basis.step(j, from);
      const Eigen::Index cols = j + 1;
      // Convergence is looked at the end of a cycle only. (Looking every second step
      // saved 7 % of the solves on the arch, but a window stopped that early can hold a
      // converged set that misses a member of a close cluster nearer the shift, and the
      // repeated-eigenvalue test's careful path then ran out of passes.)
      if (spanned || cols == m)
        if (analyse(cols, spanned) || spanned) {
          out.operations = basis.operations();
          out.fresh_starts = basis.fresh_starts();
          return out;
        }
    }
    const Eigen::VectorXd& theta = es.eigenvalues();
    const Eigen::MatrixXd& Y = es.eigenvectors();
    // Kept Ritz vectors: the wanted ones plus some of the converged count, ARPACK's rule
    // (dsaup2; also Spectra's) for how far to restart, which balances the basis length
    // against the number of restarts.
    // (Keeping only nev: 11,000 solves on the arch at 45 Hz instead of 8,248.)
    Eigen::Index k = nev + std::min<Eigen::Index>(nconv, (m - nev) / 2);
    k = std::min(k, m - 1);
    Eigen::MatrixXd Yk(m, k);
    for (Eigen::Index i = 0; i < k; ++i) Yk.col(i) = Y.col(order[static_cast<size_t>(i)]);
    Eigen::MatrixXd& V = basis.V();
    Eigen::MatrixXd& Z = basis.Z();
    Eigen::MatrixXd& H = basis.H();
    Eigen::MatrixXd VY(V.rows(), k);
    kernels::multiply(V.rows(), m, k, V.data(), V.rows(), Yk.data(), m, VY.data(), VY.rows());
    V.leftCols(k) = VY;
    // Z = M V for the kept vectors by k mass products rather than Z Y_k: a product with
    // the arch's M costs 0.08 ms, a column of the n x m by m x k product twice that
    // (bench_fem BM_ArchShiftedLdlt/2).
    basis.masses(k, V.data(), V.rows(), Z.data(), Z.rows());
    H.setZero();
    for (Eigen::Index i = 0; i < k; ++i) {
      H(i, i) = theta[order[static_cast<size_t>(i)]];
      H(i, k) = H(k, i) = beta * Yk(m - 1, i);
    }
    if (!basis.continue_from_residual(k)) return out;
    from = k;
  }
  return out;
}

}  // namespace vbi::linsolve::detail
