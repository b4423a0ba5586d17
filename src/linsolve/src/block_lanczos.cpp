// Block Lanczos for the shift-inverted pencil, S = (K - sigma M)^-1 M, which is
// self-adjoint in the M inner product with eigenvalues theta = 1 / (lambda - sigma)
// (Ericsson and Ruhe, Math. Comp. 35 (1980) 1251-1268; Grimes, Lewis and Simon, SIAM J.
// Matrix Anal. Appl. 15 (1994) 228-272, the block form). The basis is kept fully
// M-orthogonal by block classical Gram-Schmidt applied twice (Giraud et al., Numer. Math.
// 101 (2005) 87-100), so every inner product is a matrix-matrix product; the projected
// matrix is formed explicitly, H = V^T M S V, rather than from the three-term recurrence.
// When the basis is full it is restarted with the wanted Ritz vectors plus the next
// Krylov block (thick restart: Wu and Simon, SIAM J. Matrix Anal. Appl. 22 (2000)
// 602-616; Stewart's Krylov-Schur, SIAM J. Matrix Anal. Appl. 23 (2001) 601-614).
#include "block_lanczos.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace vbi::linsolve::detail {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

class Basis {
 public:
  Basis(const Eigen::SparseMatrix<double>& M, const MatrixXd* deflate, Index capacity)
      : M_(M), D_(deflate) {
    const Index n = M.rows();
    V_.resize(n, capacity);
    MV_.resize(n, capacity);
    if (D_ != nullptr && D_->cols() > 0) MD_ = M * *D_;
  }

  Index size() const { return k_; }
  const MatrixXd& V() const { return V_; }
  MatrixXd& V() { return V_; }
  MatrixXd& MV() { return MV_; }
  void resize(Index k) { k_ = k; }

  /// M-orthonormalises W against the deflated space, the basis and itself; columns
  /// that vanish (W nearly inside the basis) are replaced by random directions.
  /// Returns M W.
  MatrixXd orthonormalise(MatrixXd& W) {
    const bool deflating = D_ != nullptr && D_->cols() > 0;
    for (int attempt = 0;; ++attempt) {
      for (int pass = 0; pass < 2; ++pass) {
        if (deflating) W.noalias() -= *D_ * (MD_.transpose() * W);
        if (k_ > 0) W.noalias() -= V_.leftCols(k_) * (MV_.leftCols(k_).transpose() * W);
      }
      MatrixXd MW = M_ * W;
      bool replaced = false;
      for (Index j = 0; j < W.cols(); ++j) {
        const double before = std::sqrt(std::max(W.col(j).dot(MW.col(j)), 0.0));
        for (int pass = 0; pass < 2; ++pass)
          for (Index i = 0; i < j; ++i) {
            const double c = MW.col(i).dot(W.col(j));
            W.col(j) -= c * W.col(i);
            MW.col(j) -= c * MW.col(i);
          }
        const double norm = std::sqrt(std::max(W.col(j).dot(MW.col(j)), 0.0));
        if (!(norm > 1e-8 * before)) {
          for (Index i = 0; i < W.rows(); ++i) W(i, j) = uniform_(rng_);
          replaced = true;
        } else {
          W.col(j) /= norm;
          MW.col(j) /= norm;
        }
      }
      if (!replaced || attempt == 8) {
        MW.noalias() = M_ * W;  // fresh, not the running updates
        return MW;
      }
    }
  }

  MatrixXd random_block(Index cols) {
    MatrixXd W(V_.rows(), cols);
    for (Index j = 0; j < cols; ++j)
      for (Index i = 0; i < W.rows(); ++i) W(i, j) = uniform_(rng_);
    return W;
  }

 private:
  const Eigen::SparseMatrix<double>& M_;
  const MatrixXd* D_;
  MatrixXd MD_, V_, MV_;
  Index k_ = 0;
  std::mt19937_64 rng_{0x9e3779b97f4a7c15ULL};  // fixed: results depend on the input only
  std::uniform_real_distribution<double> uniform_{-1.0, 1.0};
};

}  // namespace

bool nearest_pairs(const Eigen::SparseMatrix<double>& M, const CholmodLdlt& factor, double sigma,
                   int nev_in, const MatrixXd* deflate, double tol, int max_restarts,
                   NearestPairs& out) {
  const Index n = M.rows();
  const Index avail = n - (deflate != nullptr ? deflate->cols() : 0);
  const Index nev = std::min<Index>(nev_in, avail);
  if (nev < 1) return false;
  // Block size: wide enough to catch a cluster of repeated eigenvalues in one step and
  // to make the solves and inner products matrix-matrix work; the basis holds about
  // twice the wanted count, as ARPACK's default ncv = 2 nev + 1.
  const Index b = std::clamp<Index>(nev / 3, 4, 16);
  const Index capacity = std::min<Index>(avail, 2 * nev + 2 * b);
  const Index keep = std::min<Index>(nev + b / 2, capacity - b);
  if (keep < nev || capacity < b) return false;

  Basis basis(M, deflate, capacity);
  MatrixXd Z(n, capacity);  // S V
  MatrixXd H = MatrixXd::Zero(capacity, capacity);
  MatrixXd W = basis.random_block(b);
  double previous_worst = 1.0;
  for (int restarts = 0;;) {
    Index k = basis.size();
    const Index nb = std::min<Index>(b, capacity - k);
    W.conservativeResize(Eigen::NoChange, nb);
    MatrixXd MW = basis.orthonormalise(W);
    basis.V().middleCols(k, nb) = W;
    basis.MV().middleCols(k, nb) = MW;
    factor.solve_block(MW.data(), Z.col(k).data(), static_cast<int>(nb));
    H.block(0, k, k + nb, nb).noalias() =
        basis.MV().leftCols(k + nb).transpose() * Z.middleCols(k, nb);
    H.block(k, 0, nb, k) = H.block(0, k, k, nb).transpose();
    k += nb;
    basis.resize(k);
    W = Z.middleCols(k - nb, nb);  // the next Krylov block
    if (k + b <= capacity) continue;

    // Rayleigh-Ritz on the whole basis; the wanted Ritz values are the largest |theta|.
    const MatrixXd Hs = 0.5 * (H.topLeftCorner(k, k) + H.topLeftCorner(k, k).transpose());
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(Hs);
    if (es.info() != Eigen::Success) return false;
    std::vector<Index> order(static_cast<size_t>(k));
    std::iota(order.begin(), order.end(), Index{0});
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index c) {
      return std::abs(es.eigenvalues()[a]) > std::abs(es.eigenvalues()[c]);
    });
    const Index p = keep;
    MatrixXd S(k, p);
    Eigen::VectorXd theta(p);
    for (Index j = 0; j < p; ++j) {
      S.col(j) = es.eigenvectors().col(order[static_cast<size_t>(j)]);
      theta[j] = es.eigenvalues()[order[static_cast<size_t>(j)]];
    }
    MatrixXd Y = basis.V().leftCols(k) * S;
    MatrixXd SY = Z.leftCols(k) * S;
    const MatrixXd R = SY.leftCols(nev) - Y.leftCols(nev) * theta.head(nev).asDiagonal();
    const MatrixXd MR = M * R;
    bool converged = false;
    // Relative to |theta_j|, with a floor at a fraction of |theta_max| ~ ||S||_M: the
    // indefinite solves are accurate to about 1e-11 ||S||, below which no residual can go.
    // A residual that stops falling while within 100 tol is accepted too (the eigenvalue
    // error is of the order of the squared residual, Parlett 1998, thm. 11.7.1).
    double worst = 0.0;
    for (Index j = 0; j < nev; ++j) {
      const double r = std::sqrt(std::max(R.col(j).dot(MR.col(j)), 0.0)) /
                       std::max(std::abs(theta[j]), 0.2 * std::abs(theta[0]));
      worst = std::max(worst, r);
    }
    converged = worst <= tol || (worst <= 100.0 * tol && worst > 0.5 * previous_worst);
    previous_worst = worst;
    if (converged) {
      std::vector<Index> asc(static_cast<size_t>(nev));
      std::iota(asc.begin(), asc.end(), Index{0});
      std::stable_sort(asc.begin(), asc.end(), [&](Index a, Index c) {
        return sigma + 1.0 / theta[a] < sigma + 1.0 / theta[c];
      });
      out.values.resize(nev);
      out.vectors.resize(n, nev);
      for (Index j = 0; j < nev; ++j) {
        const Index s = asc[static_cast<size_t>(j)];
        out.values[j] = sigma + 1.0 / theta[s];
        out.vectors.col(j) = Y.col(s);
      }
      return true;
    }
    if (++restarts > max_restarts) return false;
    // Thick restart: the next block must be M-orthogonal to the whole old basis (it
    // carries the Ritz vectors' residual directions), so it is orthogonalised first.
    basis.orthonormalise(W);
    const MatrixXd MY = basis.MV().leftCols(k) * S;
    basis.V().leftCols(p) = Y;
    basis.MV().leftCols(p) = MY;
    Z.leftCols(p) = SY;
    H.setZero();
    H.topLeftCorner(p, p) = theta.asDiagonal();
    basis.resize(p);
  }
}

}  // namespace vbi::linsolve::detail
