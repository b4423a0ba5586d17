#include "vbi/linsolve/eigen.h"

#include <Spectra/MatOp/SparseGenMatProd.h>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <fmt/format.h>
#include <tbb/parallel_invoke.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <vector>

#include "block_lanczos.h"
#include "thick_lanczos.h"
#include "vbi/core/error.h"
#include "vbi/linsolve/cholmod_factor.h"
#include "vbi/linsolve/ldlt_factor.h"
#include "vbi/linsolve/mass_product.h"

namespace vbi::linsolve {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
constexpr Eigen::Index kDenseLimit = 200;

/// y = (K - sigma M)^{-1} x through one CHOLMOD factor; Spectra calls set_shift once.
class CholmodShiftInvert {
 public:
  using Scalar = double;
  CholmodShiftInvert(const SpMat& K, const SpMat& M) : K_(K), M_(M) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    SpMat A = K_ - sigma * M_;
    A.makeCompressed();
    factor_.factor(A);
  }
  void perform_op(const double* x_in, double* y_out) const { factor_.solve(x_in, y_out); }

 private:
  const SpMat& K_;
  const SpMat& M_;
  CholmodFactor factor_;
};

void normalise(EigenPairs& r, const SpMat& M) {
  for (Eigen::Index j = 0; j < r.vectors.cols(); ++j) {
    const double mm = r.vectors.col(j).dot(M * r.vectors.col(j));
    if (mm > 0.0) r.vectors.col(j) /= std::sqrt(mm);
  }
}

void sort_ascending(EigenPairs& r) {
  std::vector<Eigen::Index> order(static_cast<size_t>(r.values.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return r.values[a] < r.values[b]; });
  EigenPairs s;
  s.values.resize(r.values.size());
  s.vectors.resize(r.vectors.rows(), r.vectors.cols());
  for (size_t k = 0; k < order.size(); ++k) {
    s.values[static_cast<Eigen::Index>(k)] = r.values[order[k]];
    s.vectors.col(static_cast<Eigen::Index>(k)) = r.vectors.col(order[k]);
  }
  r = std::move(s);
}

// Small problems: the same spectral transformation done densely. With
// K - sigma M = L L^T, the eigenvalues nu of L^-1 M L^-T are 1 / (lambda - sigma),
// which also copes with a singular (lumped) M: its infinite lambdas give nu = 0.
EigenPairs dense_pairs(const SpMat& K, const SpMat& M, int count, double shift) {
  const Eigen::MatrixXd Md = Eigen::MatrixXd(M);
  const Eigen::MatrixXd A = Eigen::MatrixXd(K) - shift * Md;
  Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success)
    throw SolverError(fmt::format("K - ({:g}) M is not positive definite", shift));
  const auto L = llt.matrixL();
  Eigen::MatrixXd X = L.solve(Md);                    // L^-1 M
  Eigen::MatrixXd C = L.solve(X.transpose().eval());  // L^-1 M L^-T
  C = 0.5 * (C + C.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
  const Eigen::Index n = C.rows();
  const double nu_max = std::max(es.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  EigenPairs r;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = n - 1; k >= 0 && static_cast<int>(keep.size()) < count; --k)
    if (es.eigenvalues()[k] > 1e-13 * nu_max) keep.push_back(k);
  r.values.resize(static_cast<Eigen::Index>(keep.size()));
  r.vectors.resize(n, static_cast<Eigen::Index>(keep.size()));
  const auto LT = llt.matrixU();
  for (size_t j = 0; j < keep.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    r.values[jj] = shift + 1.0 / es.eigenvalues()[keep[j]];
    r.vectors.col(jj) = LT.solve(es.eigenvectors().col(keep[j]));
  }
  return r;
}

void check_shapes(const SpMat& K, const SpMat& M) {
  const Eigen::Index n = K.rows();
  if (K.cols() != n || M.rows() != n || M.cols() != n)
    throw SolverError(fmt::format("eigenproblem needs square K and M of one size ({}x{}, {}x{})",
                                  K.rows(), K.cols(), M.rows(), M.cols()));
}

/// y = (K - sigma M)^{-1} x by L D L^T (K - sigma M may be indefinite), optionally
/// followed by the M-orthogonal projection away from already found modes V, so the
/// Lanczos run sees only the rest of the spectrum (deflation).
class LdltShiftInvert {
 public:
  using Scalar = double;
  LdltShiftInvert(const SpMat& K, const SpMat& M, CholmodLdlt& f, const Eigen::MatrixXd* V)
      : K_(K), M_(M), f_(f), V_(V) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double) {}  // factored by the caller, which also reads the inertia
  void perform_op(const double* x_in, double* y_out) const {
    f_.solve(x_in, y_out);
    if (V_ == nullptr || V_->cols() == 0) return;
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    const Eigen::VectorXd c = V_->transpose() * (M_ * y);
    y.noalias() -= *V_ * c;
  }

 private:
  const SpMat& K_;
  const SpMat& M_;
  CholmodLdlt& f_;
  const Eigen::MatrixXd* V_;
};

/// y = M x for Spectra's B-products. Spectra's Lanczos step asks for M f twice for the
/// same residual f (its norm, then the orthogonality test), so the last two products are
/// remembered and a repeated vector is answered by a copy. M is symmetric, so the product
/// is taken row by row (M^T x on the column-major storage): contiguous dot products
/// instead of scattered column updates.
class MassProduct {
 public:
  using Scalar = double;
  explicit MassProduct(const SpMat& M) : M_(M) {
    for (auto& e : seen_) e.x.resize(M.rows()), e.y.resize(M.rows());
  }
  Eigen::Index rows() const { return M_.rows(); }
  Eigen::Index cols() const { return M_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Index n = M_.rows();
    for (Entry& e : seen_)
      if (e.valid && std::equal(x_in, x_in + n, e.x.data())) {
        std::copy(e.y.data(), e.y.data() + n, y_out);
        return;
      }
    Entry& e = seen_[next_];
    next_ = 1 - next_;
    e.x = Eigen::Map<const Eigen::VectorXd>(x_in, n);
    e.y.noalias() = M_.transpose() * e.x;
    e.valid = true;
    std::copy(e.y.data(), e.y.data() + n, y_out);
  }

 private:
  struct Entry {
    Eigen::VectorXd x, y;
    bool valid = false;
  };
  const SpMat& M_;
  // A memo of pure products: perform_op stays logically const, as Spectra requires.
  mutable Entry seen_[2];
  mutable int next_ = 0;
};

/// Eigenpairs found around one shift. Every eigenvalue with |lambda - sigma| < radius
/// is among `values` (Lanczos nearest-to-sigma selection), which is what the Sturm
/// checks then confirm.
///
/// A window's vectors stay where the Lanczos run left them: values[j]'s vector is column
/// column[j], and it is M-normalised (and copied out) only when the pair is accepted. On the
/// arch about a quarter of the pairs a window finds are never accepted, and sorting and
/// normalising the whole window first was a copy of every vector and a mass product for
/// each (normalise() alone was 1.7 % of a cold numbers-only study's CPU, perf). A settled
/// window (the careful path's, which deflates against its vectors) holds them normalised
/// and in ascending order.
struct Window {
  double sigma = 0.0;
  double radius = 0.0;
  int below = 0;           ///< Sturm count at sigma: eigenvalues below it
  Eigen::VectorXd values;  // ascending
  Eigen::MatrixXd vectors;
  std::vector<Eigen::Index> column;  ///< vectors' column of values[j]
  bool settled = false;              ///< vectors M-normalised, column[j] == j

  /// The M-normalised vector of values[j] into dst (normalise()'s operations, with M x
  /// taken row by row into `scratch` as the Lanczos step takes it: the same bits as
  /// normalise()'s M x for the bitwise symmetric M that assembly gives).
  void normalised_vector(const SpMat& M, Eigen::Index j, Eigen::Ref<Eigen::VectorXd> dst,
                         Eigen::VectorXd& scratch) const {
    const auto src = vectors.col(column[static_cast<std::size_t>(j)]);
    if (settled) {
      dst = src;
      return;
    }
    scratch.resize(M.rows());
    symmetric_product(M, src.data(), scratch.data());
    const double mm = src.dot(scratch);
    if (mm > 0.0)
      dst = src / std::sqrt(mm);
    else
      dst = src;
  }
};

/// Puts the window's vectors M-normalised in ascending order of their values, as the
/// careful path needs them (it deflates against them and merges windows).
void settle(Window& w, const SpMat& M) {
  if (w.settled) return;
  Eigen::MatrixXd v(w.vectors.rows(), w.values.size());
  Eigen::VectorXd scratch;
  for (Eigen::Index j = 0; j < w.values.size(); ++j) w.normalised_vector(M, j, v.col(j), scratch);
  w.vectors = std::move(v);
  std::iota(w.column.begin(), w.column.end(), Eigen::Index{0});
  w.settled = true;
}

class Slicer {
 public:
  Slicer(const SpMat& K, const SpMat& M, SliceStats& stats, bool spectra = false, int block = 1)
      : K_(K), M_(M), stats_(stats), spectra_(spectra), block_(block) {
    A_ = K - M;  // the pattern of K - sigma M for every sigma (Eigen keeps cancellations)
    A_.makeCompressed();
    // K's and M's values on that pattern (zero where one has no entry), so that forming
    // K - sigma M is one pass over two arrays; Eigen's sparse difference merged the two
    // patterns again for every shift (1 % of a cold modal solve, perf).
    const Eigen::Index nnz = A_.nonZeros();
    k_on_a_.assign(static_cast<std::size_t>(nnz), 0.0);
    m_on_a_.assign(static_cast<std::size_t>(nnz), 0.0);
    spread(K, k_on_a_);
    spread(M, m_on_a_);
  }

  /// Factors K - sigma M; returns the number of eigenvalues below sigma.
  int factor_at(double sigma) {
    ++stats_.factorizations;
    assemble(sigma);
    f_.factor(A_);
    return f_.negative_pivots();
  }

  /// Inertia at x, nudged inside [x, x_hi) when K - x M happens to be singular.
  int count_below(double x, double x_hi) { return count_at(x, x_hi); }
  /// As count_below, and x becomes the point actually factored.
  int count_at(double& x, double x_hi) {
    for (int k = 0; k < 4; ++k) {
      try {
        return factor_at(x);
      } catch (const SolverError&) {
        x += 0.125 * (x_hi - x);
      }
    }
    throw SolverError(fmt::format("K - sigma M stays singular near sigma = {:g}", x));
  }

  /// The `nev` eigenpairs nearest sigma (of the part M-orthogonal to deflate, if given).
  Window solve(double sigma, int nev, const Eigen::MatrixXd* deflate) {
    const int below = factor_near(sigma);
    return lanczos(sigma, below, nev, deflate);
  }

  /// Factors K - sigma M at sigma or, when that is singular, a shift nudged just above
  /// (sigma is updated); returns the number of eigenvalues below it.
  int factor_near(double& sigma) {
    const double step = 1e-7 * std::max(std::abs(sigma), 1.0);
    for (int k = 0;; ++k) {
      try {
        return factor_at(sigma);
      } catch (const SolverError&) {
        if (k == 3) throw;
        sigma += step;  // exactly on an eigenvalue: any nearby shift serves
      }
    }
  }

  /// The window at the shift factored last (sigma, with `below` eigenvalues under it).
  Window lanczos(double sigma, int below, int nev, const Eigen::MatrixXd* deflate) {
    const Eigen::Index n = K_.rows();
    Eigen::Index ncv = std::min<Eigen::Index>(n, 2 * static_cast<Eigen::Index>(nev) + 1);
    auto window = [&](EigenPairs&& r) {
      Window w;
      w.sigma = sigma;
      w.below = below;
      // The order sort_ascending gives (the same sort of the same indices).
      w.column.resize(static_cast<std::size_t>(r.values.size()));
      std::iota(w.column.begin(), w.column.end(), Eigen::Index{0});
      std::sort(w.column.begin(), w.column.end(),
                [&](Eigen::Index a, Eigen::Index b) { return r.values[a] < r.values[b]; });
      w.values.resize(r.values.size());
      for (Eigen::Index j = 0; j < r.values.size(); ++j)
        w.values[j] = r.values[w.column[static_cast<std::size_t>(j)]];
      w.vectors = std::move(r.vectors);
      w.radius = (w.values.array() - sigma).abs().maxCoeff();
      return w;
    };
    if (!spectra_) {
      const std::function<void(const double*, double*)> solve = [this](const double* x, double* y) {
        f_.solve(x, y);
      };
      const detail::BlockSolve block_solve = [this](const double* x, int ncol, double* y) {
        f_.solve(x, ncol, y);
      };
      for (int attempt = 0; attempt < 3; ++attempt) {
        // The block solver when its basis fits (not converged otherwise, without work).
        detail::LanczosResult lr;
        const bool block = block_ > 1 && nev + 2 * block_ <= ncv && ncv + 2 * block_ <= n;
        if (block)
          lr = detail::block_thick_restart_lanczos(block_solve, M_, deflate, nev,
                                                   static_cast<int>(ncv), block_, 1e-10, 1000);
        else
          lr = detail::thick_restart_lanczos(solve, M_, deflate, nev, static_cast<int>(ncv), 1e-10,
                                             1000);
        ++stats_.lanczos_runs;
        ++stats_.thick_restart_runs;
        stats_.block_runs += block ? 1 : 0;
        stats_.operator_solves += lr.operations;
        stats_.fresh_starts += lr.fresh_starts;
        if (lr.converged) {
          EigenPairs r;
          r.values = sigma + lr.theta.array().inverse();
          r.vectors = std::move(lr.vectors);
          return window(std::move(r));
        }
        ncv = std::min<Eigen::Index>(n, 2 * ncv);
        if (ncv <= nev) break;
      }
      throw SolverError(fmt::format(
          "thick-restart Lanczos did not converge for {} eigenpairs at shift {:g} (n = {})", nev,
          sigma, n));
    }
    LdltShiftInvert op(K_, M_, f_, deflate);
    MassProduct bop(M_);
    for (int attempt = 0; attempt < 3; ++attempt) {
      Spectra::SymGEigsShiftSolver<LdltShiftInvert, MassProduct, Spectra::GEigsMode::ShiftInvert>
          solver(op, bop, nev, ncv, sigma);
      solver.init();
      solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10, Spectra::SortRule::SmallestAlge);
      ++stats_.lanczos_runs;
      stats_.operator_solves += solver.num_operations();
      if (solver.info() == Spectra::CompInfo::Successful)
        return window(EigenPairs{solver.eigenvalues(), solver.eigenvectors()});
      ncv = std::min<Eigen::Index>(n, 2 * ncv);
      if (ncv <= nev) break;
    }
    throw SolverError(fmt::format(
        "shift-invert Lanczos did not converge for {} eigenpairs at shift {:g} (n = {})", nev,
        sigma, n));
  }

 private:
  void assemble(double sigma) {
    // A_ = K - sigma M on the fixed union pattern, without reallocating: k - sigma m, with
    // k or m zero where only the other has an entry, is what Eigen's K_ - sigma * M_ gives
    // there (k - 0, or 0 - sigma m), bit for bit.
    double* a = A_.valuePtr();
    const double* k = k_on_a_.data();
    const double* m = m_on_a_.data();
    const std::size_t nnz = k_on_a_.size();
    for (std::size_t e = 0; e < nnz; ++e) a[e] = k[e] - sigma * m[e];
  }

  /// B's values at their places in A_'s pattern (which holds B's).
  void spread(const SpMat& B, std::vector<double>& on_a) const {
    for (Eigen::Index c = 0; c < B.outerSize(); ++c) {
      Eigen::Index e = A_.outerIndexPtr()[c];
      for (SpMat::InnerIterator it(B, c); it; ++it) {
        while (A_.innerIndexPtr()[e] != it.row()) ++e;
        on_a[static_cast<std::size_t>(e)] = it.value();
      }
    }
  }

  const SpMat& K_;
  const SpMat& M_;
  SliceStats& stats_;
  bool spectra_;
  int block_;
  SpMat A_;
  std::vector<double> k_on_a_, m_on_a_;  ///< K's and M's values on A_'s pattern
  CholmodLdlt f_;
};

/// Merges a deflated run into w (same shift): the union holds every eigenvalue within
/// the deflated run's radius, as that run saw the whole M-complement of w.
void merge(Window& w, Window&& extra, const SpMat& M) {
  settle(w, M);
  settle(extra, M);
  EigenPairs r;
  r.values.resize(w.values.size() + extra.values.size());
  r.values << w.values, extra.values;
  r.vectors.resize(w.vectors.rows(), r.values.size());
  r.vectors << w.vectors, extra.vectors;
  sort_ascending(r);
  w.values = std::move(r.values);
  w.vectors = std::move(r.vectors);
  w.column.resize(static_cast<std::size_t>(w.values.size()));
  std::iota(w.column.begin(), w.column.end(), Eigen::Index{0});
  w.radius = extra.radius;
}

bool real_gap(double a, double b) {
  return b - a > 1e-8 * std::max({std::abs(a), std::abs(b), 1e-300});
}

/// Columns reserved for an interval's eigenvectors in a matrix shared with other intervals.
struct VectorSlot {
  Eigen::MatrixXd* matrix = nullptr;
  Eigen::Index first = 0, count = 0;
};

/// One interval's slicing (the body of sliced_eigenpairs, which may split the interval).
/// With a slot of exactly as many columns as the interval yields, the eigenvectors are
/// written there and the result holds the values only; otherwise into the result.
EigenPairs slice_interval(const SpMat& K, const SpMat& M, double lower, double upper, int max_count,
                          const SliceOptions& options, SliceStats& stats, VectorSlot slot = {});

}  // namespace

EigenPairs single_shift_eigenpairs(const SpMat& K, const SpMat& M, int count, double shift) {
  const Eigen::Index n = K.rows();
  if (K.cols() != n || M.rows() != n || M.cols() != n)
    throw SolverError(fmt::format("eigenproblem needs square K and M of one size ({}x{}, {}x{})",
                                  K.rows(), K.cols(), M.rows(), M.cols()));
  if (count < 1 || count > n)
    throw SolverError(fmt::format("asked for {} eigenpairs of a {} x {} problem", count, n, n));

  EigenPairs r;
  Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * count + 1, count + 20));
  if (n <= kDenseLimit || ncv <= count) {
    r = dense_pairs(K, M, count, shift);
  } else {
    CholmodShiftInvert op(K, M);
    Spectra::SparseSymMatProd<double> bop(M);
    bool done = false;
    for (int attempt = 0; attempt < 3 && !done; ++attempt) {
      Spectra::SymGEigsShiftSolver<CholmodShiftInvert, Spectra::SparseSymMatProd<double>,
                                   Spectra::GEigsMode::ShiftInvert>
          solver(op, bop, count, ncv, shift);
      solver.init();
      solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10, Spectra::SortRule::SmallestAlge);
      if (solver.info() == Spectra::CompInfo::Successful) {
        r.values = solver.eigenvalues();
        r.vectors = solver.eigenvectors();
        done = true;
      } else {
        ncv = std::min<Eigen::Index>(n, 2 * ncv);
      }
    }
    if (!done)
      throw SolverError(fmt::format(
          "shift-invert Lanczos did not converge for {} eigenpairs (n = {}, shift {:g})", count, n,
          shift));
  }
  normalise(r, M);
  sort_ascending(r);
  return r;
}

EigenPairs lowest_eigenpairs(const SpMat& K, const SpMat& M, int count, double shift) {
  const SliceOptions options;
  if (count > options.slice_threshold_modes && K.rows() > 4 * count)
    return sliced_eigenpairs(K, M, shift, std::numeric_limits<double>::infinity(), count, options);
  return single_shift_eigenpairs(K, M, count, shift);
}

EigenPairs sliced_eigenpairs(const SpMat& K, const SpMat& M, double lower, double upper,
                             int max_count, const SliceOptions& options) {
  check_shapes(K, M);
  const Eigen::Index n = K.rows();
  if (max_count < 1) throw SolverError(fmt::format("asked for {} eigenpairs", max_count));
  if (!(upper > lower))
    throw SolverError(fmt::format("empty eigenvalue interval ({:g}, {:g})", lower, upper));
  if (options.window_modes < 8)
    throw SolverError(fmt::format("window_modes must be >= 8, got {}", options.window_modes));

  if (n <= kDenseLimit) {
    // Small problems densely, when K - lower M is positive definite as dense_pairs needs.
    try {
      EigenPairs d = dense_pairs(K, M, static_cast<int>(n), lower);
      normalise(d, M);
      sort_ascending(d);
      Eigen::Index keep = 0;
      while (keep < d.values.size() && keep < max_count && d.values[keep] < upper) ++keep;
      d.values.conservativeResize(keep);
      d.vectors.conservativeResize(Eigen::NoChange, keep);
      return d;
    } catch (const SolverError&) {
    }
  }

  SliceStats local_stats;
  SliceStats& stats = options.stats ? *options.stats : local_stats;
  stats = SliceStats{};
  if (!std::isfinite(upper) || options.parallel_min_modes <= 0)
    return slice_interval(K, M, lower, upper, max_count, options, stats);

  // Two halves solved concurrently (through the caller's TBB arena, so `--jobs 1` stays on
  // one thread): each is sliced and Sturm-checked on its own, between lower, a split point
  // and upper. The split depends only on K, M and the interval, never on the thread count,
  // so the pairs are the same however many threads run them.
  Slicer probe(K, M, stats);
  const int below_lower = probe.factor_at(lower);
  double top = upper;
  const int below_upper = probe.count_at(top, upper + 1e-9 * std::max(std::abs(upper), 1.0));
  const int total = below_upper - below_lower;
  if (total > max_count || total < options.parallel_min_modes)
    return slice_interval(K, M, lower, upper, max_count, options, stats);
  // Half the count below the split. Slender structures have N(lambda) close to linear in
  // sqrt(lambda) (modes evenly spaced in frequency, as for a beam: f_j ~ j^2 bending, j
  // axial, with the mix of both here), so the point is sought by regula falsi on
  // s = sqrt(lambda - lower) between the two known counts; a count within 10 % of the
  // half is enough, as the halves need not be equal for the result, only for the balance.
  double s_lo = 0.0, s_hi = std::sqrt(upper - lower);
  int c_lo = 0, c_hi = total;
  double mid = 0.0;
  int below_mid = 0;
  for (int it = 0; it < 4; ++it) {
    const double t = (0.5 * total - c_lo) / std::max(c_hi - c_lo, 1);
    const double s_mid = s_lo + std::clamp(t, 0.1, 0.9) * (s_hi - s_lo);
    mid = lower + s_mid * s_mid;
    below_mid = probe.count_at(mid, upper) - below_lower;
    if (std::abs(below_mid - 0.5 * total) <= 0.1 * total) break;
    if (below_mid < 0.5 * total)
      s_lo = std::sqrt(mid - lower), c_lo = below_mid;
    else
      s_hi = std::sqrt(mid - lower), c_hi = below_mid;
  }
  if (below_mid <= 0 || below_mid >= total)
    return slice_interval(K, M, lower, upper, max_count, options, stats);
  // The halves write their vectors straight into the result: on the arch a copy of them
  // was another 225 MB of fresh pages per bridge (a third of the modal phase's page faults).
  EigenPairs out;
  out.vectors.resize(n, total);
  EigenPairs parts[2];
  SliceStats part_stats[2];
  const VectorSlot slots[2] = {{&out.vectors, 0, below_mid},
                               {&out.vectors, below_mid, total - below_mid}};
  tbb::parallel_invoke(
      [&] {
        parts[0] = slice_interval(K, M, lower, mid, max_count, options, part_stats[0], slots[0]);
      },
      [&] {
        parts[1] = slice_interval(K, M, mid, upper, max_count, options, part_stats[1], slots[1]);
      });
  for (const SliceStats& p : part_stats) {
    stats.factorizations += p.factorizations;
    stats.lanczos_runs += p.lanczos_runs;
    stats.operator_solves += p.operator_solves;
    stats.careful_windows += p.careful_windows;
    stats.thick_restart_runs += p.thick_restart_runs;
    stats.shift_probes += p.shift_probes;
    stats.fresh_starts += p.fresh_starts;
    stats.block_runs += p.block_runs;
  }
  const Eigen::Index n0 = parts[0].values.size(), n1 = parts[1].values.size();
  out.values.resize(n0 + n1);
  out.values << parts[0].values, parts[1].values;
  // A half yields exactly its own count of pairs, and wrote them into its slot when that
  // count was the probe's. One whose count differed (not seen on the arch, but handled)
  // kept its vectors: then the result is put together from both places.
  const bool in_place[2] = {n0 == below_mid, n1 == total - below_mid};
  if (!in_place[0] || !in_place[1]) {
    Eigen::MatrixXd v(n, n0 + n1);
    v.leftCols(n0) = in_place[0] ? out.vectors.leftCols(n0) : parts[0].vectors;
    v.rightCols(n1) = in_place[1] ? out.vectors.middleCols(below_mid, n1) : parts[1].vectors;
    out.vectors = std::move(v);
  }
  return out;
}

namespace {

EigenPairs slice_interval(const SpMat& K, const SpMat& M, double lower, double upper, int max_count,
                          const SliceOptions& options, SliceStats& stats, VectorSlot slot) {
  const Eigen::Index n = K.rows();
  Slicer slicer(K, M, stats, options.spectra_windows, std::max(options.lanczos_block, 1));
  const int below_lower = slicer.factor_at(lower);
  const bool bounded = std::isfinite(upper);
  const int below_upper =
      bounded ? slicer.count_below(upper, upper + 1e-9 * std::max(std::abs(upper), 1.0))
              : static_cast<int>(n);
  const int wanted = std::min(max_count, below_upper - below_lower);
  if (wanted > n - below_lower)
    throw SolverError(
        fmt::format("asked for {} eigenpairs above {:g} of a {} x {} problem with only {}",
                    max_count, lower, n, n, n - below_lower));
  EigenPairs out;
  out.values.resize(std::max(wanted, 0));
  const bool in_slot = slot.matrix != nullptr && slot.count == wanted;
  if (!in_slot) out.vectors.resize(n, std::max(wanted, 0));
  if (wanted <= 0) return out;

  // Accepted pairs go straight into `out` (or the slot), in ascending order (the windows
  // move up).
  int accepted = 0;
  Eigen::VectorXd scratch;  // M x of the vector being normalised
  auto accept = [&](const Window& w, Eigen::Index j) {
    if (accepted >= wanted) return;  // a count request: the lowest `wanted` are kept
    out.values[accepted] = w.values[j];
    if (in_slot)
      w.normalised_vector(M, j, slot.matrix->col(slot.first + accepted), scratch);
    else
      w.normalised_vector(M, j, out.vectors.col(accepted), scratch);
    ++accepted;
  };

  // Two ways to verify a window. The careful one (Slicer's original scheme) cuts the
  // window in a spectral gap and factors K - cut M for the Sturm count there. The fast one
  // saves that factorization: the next window's shift is factored anyway, and its count
  // verifies the previous window's pairs below the cut together with its own between the
  // cut and its shift. So everything in (lower, P) is verified, where P is the last shift
  // whose count matched; the previous window's pairs in (P, b) are pending until the next
  // shift's count confirms them. Any mismatch (a missed copy of a repeated eigenvalue, or
  // an eigenvalue too close to a shift to be classified) throws the pending pairs away and
  // redoes the stretch from P the careful way, which deflates and recounts as needed.
  double P = lower;
  int below_P = below_lower;
  double b = lower;  // the next window must reach down to b
  Window prev;
  std::vector<Eigen::Index> pending;  // prev's pairs in (P, b)
  bool careful = false;
  double offset = 0.0;  // sigma - b of the next window
  const int m = static_cast<int>(std::min<Eigen::Index>(options.window_modes, n / 2));
  auto values_in = [](const Window& w, double lo, double hi) {
    std::vector<Eigen::Index> idx;  // ascending, as w.values is
    for (Eigen::Index j = 0; j < w.values.size(); ++j)
      if (w.values[j] > lo && w.values[j] < hi) idx.push_back(j);
    return idx;
  };
  auto fall_back = [&]() {
    pending.clear();
    b = P;
    careful = true;
    offset = 0.0;
  };
  // Cut in a wide relative gap of the found values val(0) < ... < val(p-1) below top,
  // taking at least `first` of them. Cutting in a gap keeps clusters inside one window (so
  // the windows' vectors stay M-orthogonal) and K - cut M well away from singular. Of the
  // gaps at least a quarter as wide as the widest, the highest is taken: a cut near the top
  // keeps more of the window's converged pairs (36 windows instead of 43 for the arch's 539
  // modes below 20 Hz, bench_fem BM_ArchSliceWindow). Returns the number taken, or -1.
  auto choose_cut = [](const Window& w, const std::vector<Eigen::Index>& cand, int first,
                       double top, double& cut) {
    const int p = static_cast<int>(cand.size());
    auto val = [&](int i) { return w.values[cand[static_cast<size_t>(i)]]; };
    auto rel_gap = [&](int i) {
      const double lo = val(i - 1);
      const double hi = i < p ? val(i) : top;
      if (!real_gap(lo, hi)) return -1.0;
      return (hi - lo) / std::max({std::abs(lo), std::abs(hi), 1e-300});
    };
    double best = -1.0;
    for (int i = std::max(first, 1); i <= p; ++i) best = std::max(best, rel_gap(i));
    constexpr double kGapFraction = 0.25;
    if (best > 0.0)
      for (int i = p; i >= std::max(first, 1); --i)
        if (rel_gap(i) >= kGapFraction * best) {
          cut = 0.5 * (val(i - 1) + (i < p ? val(i) : top));
          return i;
        }
    return -1;
  };

  while (accepted < wanted) {
    const int open = wanted - accepted - static_cast<int>(pending.size());
    // A small remainder seen from b needs no more than itself (plus a gap to cut in).
    const int nev = offset == 0.0 ? std::min(m, std::max(open, 1) + 8) : m;
    const int nev_w = std::min<int>(nev, static_cast<int>(n / 2));
    Window w;
    if (offset > 0.0) {
      // The factorization at the shift counts the eigenvalues between b and it before any
      // Lanczos step. A window reaches down to b only if fewer than about half its pairs
      // lie there (the other half is above the shift), so a shift with more is moved
      // down in proportion and factored again: a factorization (15 ms on the arch,
      // bench_fem BM_ArchShiftedLdlt/0) instead of a whole window solved in vain (about
      // one in five at 45 Hz before, each some 85 solves of 0.6 ms).
      double sigma = b + offset;
      int below = slicer.factor_near(sigma);
      // Limits tried on the arch at 45 Hz (window 24): moving shifts with more than 0.5 of
      // the window inside to 0.42 left 5 of 84 windows short; 0.45 to 0.4, none, and 6313
      // solves instead of 8248 (0.42 to 0.38: 6687).
      constexpr double kMostInside = 0.45, kAimInside = 0.4;
      for (int probe = 0; probe < 3; ++probe) {
        const int inside = below - below_P - static_cast<int>(pending.size());
        if (inside <= kMostInside * nev_w) break;
        offset *= kAimInside * nev_w / inside;
        sigma = b + offset;
        below = slicer.factor_near(sigma);
        ++stats.shift_probes;
      }
      w = slicer.lanczos(sigma, below, nev_w, nullptr);
    } else {
      w = slicer.solve(b, nev_w, nullptr);
    }
    if (w.sigma - w.radius >= b) {
      // The window does not reach down to b: move it closer (at b it always reaches).
      offset = offset < 1e-3 * (std::abs(b) + 1.0) ? 0.0 : 0.5 * offset;
      continue;
    }
    const double top = w.sigma + w.radius;

    if (!careful) {
      bool ambiguous = false;  // a found value too close to the shift to classify
      for (Eigen::Index j = 0; j < w.values.size(); ++j)
        ambiguous =
            ambiguous || !real_gap(std::min(w.values[j], w.sigma), std::max(w.values[j], w.sigma));
      const std::vector<Eigen::Index> to_upper = values_in(w, b, upper);
      if (bounded && below_upper - below_P == static_cast<int>(pending.size() + to_upper.size())) {
        // The count at upper confirms every pending and found pair up to it: done.
        for (Eigen::Index j : pending) accept(prev, j);
        for (Eigen::Index j : to_upper) accept(w, j);
        break;
      }
      const std::vector<Eigen::Index> low = values_in(w, b, w.sigma);
      if (ambiguous || (bounded && w.sigma >= upper) ||
          w.below - below_P != static_cast<int>(pending.size() + low.size())) {
        fall_back();
        continue;
      }
      for (Eigen::Index j : pending) accept(prev, j);
      for (Eigen::Index j : low) accept(w, j);
      pending.clear();
      P = w.sigma;
      below_P = w.below;
      b = P;
      if (accepted < wanted) {
        const std::vector<Eigen::Index> high = values_in(w, w.sigma, top);
        const int q = static_cast<int>(high.size());
        const int rest = wanted - accepted;
        const int first = rest <= q ? std::max(rest, (q + 1) / 2) : (q + 1) / 2;
        double cut = 0.0;
        const int take = q == 0 ? -1 : choose_cut(w, high, first, top, cut);
        if (take > 0 && accepted + take >= wanted) {
          // The last window of a count request: verify it now rather than by another.
          const int below_cut = slicer.count_below(cut, take < q ? w.values[high[take]] : top);
          if (below_cut - below_P == take) {
            for (int i = 0; i < take; ++i) accept(w, high[static_cast<size_t>(i)]);
            break;
          }
          fall_back();
          continue;
        }
        if (take > 0) {
          pending.assign(high.begin(), high.begin() + take);
          b = cut;
        }
      }
      if (accepted >= wanted) break;
    } else {
      ++stats.careful_windows;
      settle(w, M);  // its vectors deflate the next search
      bool verified = false;
      for (int pass = 0; pass < 6 && !verified; ++pass) {
        const double w_top = w.sigma + w.radius;
        const std::vector<Eigen::Index> cand = values_in(w, b, w_top);  // (b, top), ascending
        // Eigenvalues exactly at top (the farthest found) cannot be trusted as complete.
        const int p = static_cast<int>(cand.size());
        const int remaining = wanted - accepted;
        int take = -1;
        double cut = 0.0;
        int below_cut = 0;
        if (bounded) {
          int in = 0;
          while (in < p && w.values[cand[static_cast<size_t>(in)]] < upper) ++in;
          // The Sturm count at upper is known: when the window holds exactly that many,
          // they are all of (b, upper).
          if (below_upper - below_P == in) take = in, cut = upper, below_cut = below_upper;
        }
        if (take < 0 && p == 0) {
          take = 0, cut = 0.5 * (b + w_top);
          below_cut = slicer.count_below(cut, w_top);
        } else if (take < 0) {
          const int first = remaining <= p ? std::max(remaining, (p + 1) / 2) : (p + 1) / 2;
          take = choose_cut(w, cand, first, w_top, cut);
          if (take < 0) break;  // no gap: a wider window is needed
          below_cut =
              slicer.count_below(cut, take < p ? w.values[cand[static_cast<size_t>(take)]] : w_top);
        }
        if (below_cut - below_P == take) {
          for (int i = 0; i < take; ++i) accept(w, cand[static_cast<size_t>(i)]);
          b = P = cut;
          below_P = below_cut;
          verified = true;
        } else if (below_cut - below_P > take) {
          // Lanczos missed some (e.g. copies of a repeated eigenvalue): search again in
          // the M-complement of what this window found, for at least as many as missing.
          const int missing = below_cut - below_P - take;
          Window extra = slicer.solve(
              w.sigma, std::min<int>(std::max({8, m / 2, missing + 4}), static_cast<int>(n / 2)),
              &w.vectors);
          merge(w, std::move(extra), M);
        } else {
          throw SolverError(fmt::format(
              "spectrum slicing found {} eigenvalues in ({:g}, {:g}) but the Sturm count is {}",
              take, b, cut, below_cut - below_P));
        }
      }
      if (!verified) {
        if (m >= n / 2)
          throw SolverError(
              fmt::format("spectrum slicing could not resolve the eigenvalues above {:g}", b));
        throw SolverError(fmt::format(
            "spectrum slicing found no verifiable cut above {:g}; raise window_modes", b));
      }
      careful = false;
    }
    // Next shift: 0.7 of the window half-width at the density just seen, so its lower
    // reach falls a little below the new b. (At 0.8 about one window in six fell short of
    // b where the spectrum thins and had to be solved again closer.)
    int above = 0;
    for (Eigen::Index j = 0; j < w.values.size(); ++j) above += w.values[j] >= w.sigma ? 1 : 0;
    const double density = static_cast<double>(std::max(above, 1)) / std::max(w.radius, 1e-300);
    offset = 0.7 * 0.5 * static_cast<double>(m) / density;
    if (!pending.empty()) prev = std::move(w);
  }
  if (accepted < wanted)
    throw SolverError(fmt::format("spectrum slicing found {} of {} eigenpairs", accepted, wanted));
  return out;
}

}  // namespace

}  // namespace vbi::linsolve
