#include "block_lanczos.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "basis_kernels.h"

namespace vbi::linsolve::detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Eigen::Index;

/// The basis V (n x (m + b): the m of a cycle plus the residual block), Z = M V and the
/// projected matrix H = V^T M C V (symmetric, (m + b) square).
class BlockBasis {
 public:
  BlockBasis(const BlockSolve& solve, const SpMat& M, const Eigen::MatrixXd* deflate, Index m,
             Index b)
      : solve_(solve),
        M_(M),
        D_(deflate != nullptr && deflate->cols() > 0 ? deflate : nullptr),
        m_(m),
        b_(b) {
    const Index n = M.rows();
    V_.resize(n, m + b);
    Z_.resize(n, m + b);
    H_ = Eigen::MatrixXd::Zero(m + b, m + b);
    W_.resize(n, b);
    MW_.resize(n, b);
    T_.resize(n, b);
    if (D_ != nullptr) MD_ = M_.transpose() * *D_;  // M symmetric: row-wise product
  }

  Eigen::MatrixXd& V() { return V_; }
  Eigen::MatrixXd& Z() { return Z_; }
  Eigen::MatrixXd& H() { return H_; }
  const SpMat& M() const { return M_; }
  long operations() const { return operations_; }
  int fresh_starts() const { return fresh_starts_; }

  /// Y = C X for ncol contiguous columns, projected M-orthogonal to the deflated columns.
  void apply(const double* X, Index ncol, double* Y) {
    solve_(X, static_cast<int>(ncol), Y);
    operations_ += ncol;
    if (D_ != nullptr) {
      Eigen::Map<Eigen::MatrixXd> y(Y, M_.rows(), ncol);
      y.noalias() -= *D_ * (MD_.transpose() * y);
    }
  }

  /// The first block: b fixed pseudo-random vectors r, then C M r (in the range of C, as
  /// ARPACK starts its generalised modes), M-orthonormalised into columns 0..b-1.
  bool start() {
    for (Index i = 0; i < b_; ++i) random_vector(i, W_.col(i));
    MW_.noalias() = M_.transpose() * W_;
    Eigen::MatrixXd Y(W_.rows(), b_);
    apply(MW_.data(), b_, Y.data());
    W_ = Y;
    MW_.noalias() = M_.transpose() * W_;
    Eigen::VectorXd scale2(b_);
    for (Index i = 0; i < b_; ++i) scale2[i] = std::max(W_.col(i).dot(MW_.col(i)), 0.0);
    Eigen::MatrixXd R;
    return orthonormalise_block(0, scale2, R);
  }

  /// Block step at columns [j, j + b) (set). Right after a restart (j = from > 0) H holds
  /// the arrowhead coupling of the block with the kept Ritz vectors, otherwise H(j-b..j,
  /// j..j+b) is the previous block's R^T. On return the block [j + b, j + 2b) is set (the
  /// next block, or the residual block when j + b = m) and R = H(j+b.., j..) is stored
  /// both ways. Returns false when the whole space is spanned (no fresh direction left).
  bool step(Index j, Index from) {
    const Index b = b_;
    apply(Z_.col(j).data(), b, W_.data());
    // The recurrence's known part: the arrowhead right after a restart, else
    // V_{j-1} R_{j-1}^T; then the diagonal block A_j = V_j^T M W.
    if (j == from && from > 0) {
      const Eigen::MatrixXd h = H_.block(0, j, from, b);
      subtract(0, from, h);
    } else if (j > 0) {
      const Eigen::MatrixXd h = H_.block(j - b, j, b, b);
      subtract(j - b, b, h);
    }
    const Eigen::MatrixXd A = inner(j, b);
    subtract(j, b, A);
    H_.block(j, j, b, b) = A;
    // Full re-orthogonalisation by block classical Gram-Schmidt in the M-inner product,
    // a second pass only if some column's first pass removed more than was left (the
    // "twice is enough" test of thick_lanczos.h, column by column).
    const Index cols = j + b;
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::MatrixXd c = inner(0, cols);
      subtract(0, cols, c);
      H_.block(0, j, cols, b) += c;
      MW_.noalias() = M_.transpose() * W_;
      bool again = false;
      for (Index i = 0; i < b; ++i)
        again = again || c.col(i).squaredNorm() > std::max(W_.col(i).dot(MW_.col(i)), 0.0);
      if (!again) break;
    }
    // H symmetric: the diagonal block averaged with its transpose, the rest mirrored.
    const Eigen::MatrixXd Ajj = H_.block(j, j, b, b);
    H_.block(j, j, b, b) = 0.5 * (Ajj + Ajj.transpose());
    if (j > 0) H_.block(j, 0, b, j) = H_.block(0, j, j, b).transpose();
    // A column with nothing left but round-off against the size of C v (the sum of its
    // squared coefficients plus what is left) is an invariant direction.
    Eigen::VectorXd scale2(b);
    for (Index i = 0; i < b; ++i)
      scale2[i] =
          H_.block(0, j + i, cols, 1).squaredNorm() + std::max(W_.col(i).dot(MW_.col(i)), 0.0);
    Eigen::MatrixXd R;
    const bool ok = orthonormalise_block(cols, scale2, R);
    H_.block(cols, j, b, b) = R;
    H_.block(j, cols, b, b) = R.transpose();
    return ok;
  }

  /// After a restart keeping k Ritz vectors: the residual block (columns m..m+b) becomes
  /// columns k..k+b.
  void move_residual(Index k) {
    V_.middleCols(k, b_) = V_.middleCols(m_, b_);
    Z_.middleCols(k, b_) = Z_.middleCols(m_, b_);
  }

 private:
  // The two products with the basis, by chunks of kChunk rows: the chunk of W (a few
  // columns, some kilobytes) stays in L1 while each basis column's chunk streams past it
  // once, one contiguous stream at a time. (kernels::multiply, made for V Y with tens of
  // columns, keeps all m columns' streams open at once, which for four columns of W was
  // slower than Eigen's product.) Each entry is summed chunk after chunk in a fixed order.
  static constexpr Index kChunk = 512;

  /// Z(:, c0..c0+count)^T W: the M-inner products of W with those basis columns.
  Eigen::MatrixXd inner(Index c0, Index count) const {
    const Index n = M_.rows();
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(count, b_);
    for (Index r = 0; r < n; r += kChunk) {
      const Index len = std::min(kChunk, n - r);
      const auto w = W_.middleRows(r, len);
      for (Index l = 0; l < count; ++l) {
        const auto z = Z_.col(c0 + l).segment(r, len);
        for (Index q = 0; q < b_; ++q) c(l, q) += z.dot(w.col(q));
      }
    }
    return c;
  }

  /// W -= V(:, c0..c0+count) h.
  void subtract(Index c0, Index count, const Eigen::MatrixXd& h) {
    const Index n = M_.rows();
    for (Index r = 0; r < n; r += kChunk) {
      const Index len = std::min(kChunk, n - r);
      auto w = W_.middleRows(r, len);
      for (Index l = 0; l < count; ++l) {
        const auto v = V_.col(c0 + l).segment(r, len);
        for (Index q = 0; q < b_; ++q) w.col(q).noalias() -= h(l, q) * v;
      }
    }
  }

  /// splitmix64 (Steele, Lea, Flood, OOPSLA 2014): a fixed pseudo-random vector for seed
  /// `j` (a column index, or a later fresh direction's), the same on every platform.
  template <typename Col>
  void random_vector(Index j, Col&& r) const {
    std::uint64_t s = 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(j) * 0xBF58476D1CE4E5B9ull;
    for (Index i = 0; i < r.size(); ++i) {
      s += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = s;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      r[i] = static_cast<double>(z >> 11) * 0x1.0p-53 - 0.5;
    }
  }

  /// A fresh direction M-orthogonal to the first `cols` columns, into column `cols` of V
  /// and Z: C M r for a pseudo-random r, orthogonalised twice. False when nothing of it is
  /// left (the basis spans the range of C).
  bool fresh(Index cols) {
    const Index n = M_.rows();
    Eigen::VectorXd r(n), f(n);
    random_vector(cols + 7919 * (fresh_starts_ + 1), r);
    const Eigen::VectorXd mr = M_.transpose() * r;
    apply(mr.data(), 1, f.data());
    Eigen::VectorXd zf = M_.transpose() * f;
    const double before2 = f.dot(zf);
    for (int pass = 0; pass < 2 && cols > 0; ++pass) {
      const Eigen::VectorXd c = Z_.leftCols(cols).transpose() * f;
      f.noalias() -= V_.leftCols(cols) * c;
    }
    zf.noalias() = M_.transpose() * f;
    const double after2 = f.dot(zf);
    if (!(before2 > 0.0 && after2 > 1e-20 * before2)) return false;
    const double norm = std::sqrt(after2);
    V_.col(cols) = f / norm;
    Z_.col(cols) = zf / norm;
    ++fresh_starts_;
    return true;
  }

  /// W (M W in MW), M-orthogonal to the first `cols` basis columns, is M-orthonormalised
  /// into columns cols..cols+b of V and Z by modified Gram-Schmidt, twice: W = Q R. A
  /// column with only round-off left (|w|^2 <= 1e-26 scale2) is replaced by a fresh
  /// direction, its diagonal entry of R zero (no coupling to the new direction). When much of a
  /// column cancels, its M w is recomputed rather than trusted to the updates.
  bool orthonormalise_block(Index cols, const Eigen::VectorXd& scale2, Eigen::MatrixXd& R) {
    const Index b = b_;
    R = Eigen::MatrixXd::Zero(b, b);
    for (Index i = 0; i < b; ++i) {
      auto w = W_.col(i);
      auto mw = MW_.col(i);
      const double before2 = std::max(w.dot(mw), 0.0);
      for (int pass = 0; pass < 2; ++pass)
        for (Index l = 0; l < i; ++l) {
          const double r = Z_.col(cols + l).dot(w);
          w.noalias() -= r * V_.col(cols + l);
          mw.noalias() -= r * Z_.col(cols + l);
          R(l, i) += r;
        }
      double after2 = std::max(w.dot(mw), 0.0);
      if (after2 < 1e-4 * before2) {
        mw.noalias() = M_.transpose() * w;
        after2 = std::max(w.dot(mw), 0.0);
      }
      if (after2 <= 1e-26 * scale2[i] || after2 == 0.0) {
        // R(i, i) stays zero; the components along the block's earlier columns stay.
        if (!fresh(cols + i)) return false;
        continue;
      }
      const double norm = std::sqrt(after2);
      V_.col(cols + i) = w / norm;
      Z_.col(cols + i) = mw / norm;
      R(i, i) = norm;
    }
    return true;
  }

  const BlockSolve& solve_;
  const SpMat& M_;
  const Eigen::MatrixXd* D_;
  Eigen::MatrixXd MD_;
  Index m_, b_;
  Eigen::MatrixXd V_, Z_, H_, W_, MW_, T_;
  long operations_ = 0;
  int fresh_starts_ = 0;
};

}  // namespace

LanczosResult block_thick_restart_lanczos(const BlockSolve& solve, const SpMat& M,
                                          const Eigen::MatrixXd* deflate, int nev, int ncv,
                                          int block, double tol, int max_restarts) {
  const Index n = M.rows();
  const Index b = std::max(block, 1);
  const Index m = b * ((static_cast<Index>(ncv) + b - 1) / b);
  LanczosResult out;
  if (nev < 1 || nev + 2 * b > m || m + b > n) return out;
  BlockBasis basis(solve, M, deflate, m, b);
  if (!basis.start()) return out;
  const double eps23 = std::pow(std::numeric_limits<double>::epsilon(), 2.0 / 3.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  std::vector<Index> order;
  int nconv = 0;
  Eigen::MatrixXd RY;  // R Y_last: the residual couplings of the Ritz vectors
  // The Ritz pairs of the first `cols` basis vectors; true when the nev wanted converged.
  auto analyse = [&](Index cols, bool spanned) {
    es.compute(basis.H().topLeftCorner(cols, cols));
    const Eigen::VectorXd& theta = es.eigenvalues();
    const Eigen::MatrixXd& Y = es.eigenvectors();
    order.resize(static_cast<size_t>(cols));
    std::iota(order.begin(), order.end(), Index{0});
    // Largest |theta| first (nearest to the shift); ties by index, so deterministic.
    std::stable_sort(order.begin(), order.end(),
                     [&](Index a, Index c) { return std::abs(theta[a]) > std::abs(theta[c]); });
    if (spanned)
      RY = Eigen::MatrixXd::Zero(b, cols);
    else
      RY = basis.H().block(cols, cols - b, b, b) * Y.bottomRows(b);
    nconv = 0;
    for (int i = 0; i < nev && i < cols; ++i) {
      const Index r = order[static_cast<size_t>(i)];
      nconv += RY.col(r).norm() < tol * std::max(eps23, std::abs(theta[r])) ? 1 : 0;
    }
    if (nconv < nev) return false;
    out.theta.resize(nev);
    Eigen::MatrixXd Ynev(cols, nev);
    for (int i = 0; i < nev; ++i) {
      out.theta[i] = theta[order[static_cast<size_t>(i)]];
      Ynev.col(i) = Y.col(order[static_cast<size_t>(i)]);
    }
    out.vectors.resize(n, nev);
    kernels::multiply(n, cols, nev, basis.V().data(), n, Ynev.data(), cols, out.vectors.data(), n);
    out.converged = true;
    return true;
  };
  Index from = 0;
  for (int it = 0; it < max_restarts; ++it) {
    for (Index j = from; j < m; j += b) {
      const bool spanned = !basis.step(j, from);
      const Index cols = j + b;
      // Convergence is looked at the end of a cycle only, as in thick_lanczos.cpp.
      if (spanned || cols == m)
        if (analyse(cols, spanned) || spanned) {
          out.operations = basis.operations();
          out.fresh_starts = basis.fresh_starts();
          return out;
        }
    }
    const Eigen::VectorXd& theta = es.eigenvalues();
    const Eigen::MatrixXd& Y = es.eigenvectors();
    // Kept Ritz vectors: ARPACK's rule as in thick_lanczos.cpp, rounded up so that whole
    // blocks fill the rest of the cycle.
    Index k = nev + std::min<Index>(nconv, (m - nev) / 2);
    k = std::min(k, m - b);
    k = m - b * ((m - k) / b);
    Eigen::MatrixXd Yk(m, k);
    Eigen::MatrixXd RYk(b, k);
    for (Index i = 0; i < k; ++i) {
      Yk.col(i) = Y.col(order[static_cast<size_t>(i)]);
      RYk.col(i) = RY.col(order[static_cast<size_t>(i)]);
    }
    Eigen::MatrixXd& V = basis.V();
    Eigen::MatrixXd& Z = basis.Z();
    Eigen::MatrixXd& H = basis.H();
    Eigen::MatrixXd VY(n, k);
    kernels::multiply(n, m, k, V.data(), n, Yk.data(), m, VY.data(), n);
    V.leftCols(k) = VY;
    // Z = M V of the kept vectors by k mass products (cheaper than Z Y_k, thick_lanczos.cpp).
    for (Index i = 0; i < k; ++i) Z.col(i).noalias() = basis.M().transpose() * V.col(i);
    basis.move_residual(k);
    H.setZero();
    for (Index i = 0; i < k; ++i) H(i, i) = theta[order[static_cast<size_t>(i)]];
    H.block(k, 0, b, k) = RYk;
    H.block(0, k, k, b) = RYk.transpose();
    from = k;
  }
  out.operations = basis.operations();
  out.fresh_starts = basis.fresh_starts();
  return out;
}

}  // namespace vbi::linsolve::detail
