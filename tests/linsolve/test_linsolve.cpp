// CHOLMOD against Eigen's own sparse LDL^T, and the shift-invert eigensolver against
// a dense generalised eigensolver.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "vbi/core/error.h"
#include "vbi/linsolve/cholmod_factor.h"
#include "vbi/linsolve/eigen.h"
#include "vbi/linsolve/ldlt_factor.h"

namespace vbi::linsolve {
namespace {

/// Random sparse SPD matrix: B^T B + n I with a banded-plus-random pattern.
SparseMatrix random_spd(int n, unsigned seed, double diagonal_shift) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, u(rng));
    if (i + 1 < n) t.emplace_back(i, i + 1, u(rng));
    t.emplace_back(i, col(rng), u(rng));
  }
  SparseMatrix B(n, n);
  B.setFromTriplets(t.begin(), t.end());
  SparseMatrix A = SparseMatrix(B.transpose()) * B;
  for (int i = 0; i < n; ++i) A.coeffRef(i, i) += diagonal_shift;
  A.makeCompressed();
  return A;
}

TEST(Cholmod, MatchesSimplicialLdlt) {
  const int n = 800;
  const SparseMatrix A = random_spd(n, 7, 1.0);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  CholmodFactor f;
  f.factor(A);
  EXPECT_TRUE(f.factored());
  EXPECT_EQ(f.rows(), n);
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(A);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd x = f.solve(b), xr = ldlt.solve(b);
  // Both are backward stable; with cond(A) ~ 1e3 the solutions agree to ~1e-12.
  EXPECT_LT((x - xr).norm() / xr.norm(), 1e-10);
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-12);
  // The factor is reused: many right-hand sides at once, and raw arrays.
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 4);
  const Eigen::MatrixXd X = f.solve(B);
  EXPECT_LT((Eigen::MatrixXd(A * X) - B).norm() / B.norm(), 1e-12);
  Eigen::VectorXd y(n);
  f.solve(b.data(), y.data());
  EXPECT_LT((y - x).norm(), 1e-14 * x.norm());
}

TEST(Cholmod, RefactorReusesThePattern) {
  const int n = 300;
  SparseMatrix A = random_spd(n, 3, 2.0);
  CholmodFactor f;
  f.factor(A);
  SparseMatrix A2 = A;
  for (int i = 0; i < n; ++i) A2.coeffRef(i, i) += 5.0;  // same pattern, new values
  f.refactor(A2);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
  EXPECT_LT((A2 * f.solve(b) - b).norm() / b.norm(), 1e-12);
}

TEST(Cholmod, NotPositiveDefiniteNamesTheColumn) {
  SparseMatrix A(4, 4);
  A.insert(0, 0) = 2.0;
  A.insert(1, 1) = 3.0;
  A.insert(2, 2) = -1.0;
  A.insert(3, 3) = 1.0;
  A.makeCompressed();
  CholmodFactor f;
  try {
    f.factor(A);
    FAIL() << "indefinite matrix factored";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("column 2"), std::string::npos) << e.what();
  }
  EXPECT_EQ(f.failed_column(), 2);
  EXPECT_FALSE(f.factored());
}

// Up to 2,000 rows CholmodFactor uses Eigen's simplicial Cholesky (so small models never
// open CHOLMOD); above, CHOLMOD. Both paths against Eigen's LDL^T, and both report a
// matrix that is not positive definite with its failing column.
TEST(Cholmod, AboveTheSmallLimitMatchesSimplicialLdlt) {
  const int n = 2500;
  const SparseMatrix A = random_spd(n, 5, 1.0);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, -3.0);
  CholmodFactor f;
  f.factor(A);
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(A);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd x = f.solve(b), xr = ldlt.solve(b);
  EXPECT_LT((x - xr).norm() / xr.norm(), 1e-10);
  Eigen::VectorXd y(n);
  f.solve(b.data(), y.data());
  EXPECT_LT((y - x).norm(), 1e-14 * x.norm());
}

SparseMatrix diagonal_with_negative(int n, int negative) {
  SparseMatrix A(n, n);
  for (int i = 0; i < n; ++i) A.insert(i, i) = i == negative ? -1.0 : 1.0 + i % 3;
  A.makeCompressed();
  return A;
}

TEST(Cholmod, NotPositiveDefiniteNamesTheColumnOnBothPaths) {
  for (const int n : {40, 2500}) {
    const int bad = n - 7;
    CholmodFactor f;
    EXPECT_THROW(f.factor(diagonal_with_negative(n, bad)), SolverError) << n;
    EXPECT_EQ(f.failed_column(), bad) << n;
    EXPECT_FALSE(f.factored()) << n;
    // A refactor to an indefinite matrix of the same pattern reports it the same way.
    CholmodFactor g;
    g.factor(diagonal_with_negative(n, -1));
    EXPECT_THROW(g.refactor(diagonal_with_negative(n, bad)), SolverError) << n;
    EXPECT_EQ(g.failed_column(), bad) << n;
    EXPECT_FALSE(g.factored()) << n;
  }
}

TEST(Eigen, ShiftInvertLanczosMatchesDenseSolver) {
  // n = 400 is above the dense cut-over, so this runs Spectra with CHOLMOD.
  const int n = 400;
  const SparseMatrix K = random_spd(n, 11, 0.5);
  SparseMatrix M(n, n);
  for (int i = 0; i < n; ++i) M.insert(i, i) = 1.0 + 0.5 * std::sin(i);
  if (n > 1) M.coeffRef(0, 1) = M.coeffRef(1, 0) = 0.1;
  const EigenPairs ep = lowest_eigenpairs(K, M, 8, -0.1);
  const Eigen::MatrixXd Kd(K), Md(M);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(Kd, Md);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(ep.values[k], dense.eigenvalues()[k], 1e-9 * dense.eigenvalues()[k]) << k;
    const Eigen::VectorXd v = ep.vectors.col(k);
    EXPECT_NEAR(v.dot(M * v), 1.0, 1e-10);  // M-normalised
    EXPECT_LT((K * v - ep.values[k] * (M * v)).norm(), 1e-7 * (K * v).norm());
  }
}

TEST(Ldlt, NegativePivotsCountEigenvaluesBelowTheShift) {
  // Sylvester's law of inertia: the negative pivots of L D L^T of K - sigma M are the
  // eigenvalues of K x = lambda M x below sigma; checked against the dense solver.
  const int n = 300;
  const SparseMatrix K = random_spd(n, 5, 0.5);
  SparseMatrix M(n, n);
  for (int i = 0; i < n; ++i) M.insert(i, i) = 1.0 + 0.25 * std::cos(i);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense((Eigen::MatrixXd(K)),
                                                                  (Eigen::MatrixXd(M)));
  const Eigen::VectorXd& lam = dense.eigenvalues();
  CholmodLdlt f;
  for (int k : {0, 7, 120, 299}) {
    const double sigma = k == 0 ? 0.5 * lam[0] : 0.5 * (lam[k - 1] + lam[k]);
    SparseMatrix A = K - sigma * M;
    A.makeCompressed();
    f.factor(A);
    EXPECT_EQ(f.negative_pivots(), k) << sigma;
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    Eigen::VectorXd x(n);
    f.solve(b.data(), x.data());
    EXPECT_LT((A * x - b).norm(), 1e-8 * b.norm());
  }
}

TEST(Eigen, SlicedMatchesDenseSolverInAnInterval) {
  const int n = 500;
  const SparseMatrix K = random_spd(n, 3, 0.2);
  SparseMatrix M(n, n);
  for (int i = 0; i < n; ++i) M.insert(i, i) = 1.0 + 0.5 * std::sin(i);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense((Eigen::MatrixXd(K)),
                                                                  (Eigen::MatrixXd(M)));
  const Eigen::VectorXd& lam = dense.eigenvalues();
  const double upper = 0.5 * (lam[149] + lam[150]);
  SliceOptions o;
  o.window_modes = 16;  // many windows
  SliceStats stats;
  o.stats = &stats;
  // One interval or two halves solved concurrently; single-vector or block (2) Lanczos.
  for (const int config : {0, 100, 1000}) {
    const int split = config % 1000;
    o.parallel_min_modes = split;
    o.lanczos_block = config >= 1000 ? 2 : 1;
    SCOPED_TRACE(config);
    const EigenPairs ep = sliced_eigenpairs(K, M, -0.1, upper, 1000, o);
    ASSERT_EQ(ep.values.size(), 150) << split;
    EXPECT_EQ(stats.thick_restart_runs, stats.lanczos_runs);  // every window by thick restart
    EXPECT_EQ(stats.block_runs, config >= 1000 ? stats.lanczos_runs : 0);
    if (split == 0) {
      // Simple, well separated eigenvalues: every window is verified by the next shift's
      // factorization, so there is one factorization per Lanczos run, plus the two at the
      // interval's ends (the old scheme needed a second one per window, at its cut).
      EXPECT_EQ(stats.careful_windows, 0);
      // (Plus any shift moved down before its window's Lanczos run.)
      EXPECT_EQ(stats.factorizations, stats.lanczos_runs + 2 + stats.shift_probes);
      EXPECT_GT(stats.lanczos_runs, 5);
    }
    const Eigen::MatrixXd G = ep.vectors.transpose() * (M * ep.vectors);
    EXPECT_LT((G - Eigen::MatrixXd::Identity(150, 150)).cwiseAbs().maxCoeff(), 1e-8) << split;
    for (int k = 0; k < 150; ++k) EXPECT_NEAR(ep.values[k], lam[k], 1e-8 * lam[k]) << k;
  }
  // A count request (no upper bound) gives the same lowest pairs.
  const EigenPairs lo =
      sliced_eigenpairs(K, M, -0.1, std::numeric_limits<double>::infinity(), 90, o);
  ASSERT_EQ(lo.values.size(), 90);
  for (int k = 0; k < 90; ++k) EXPECT_NEAR(lo.values[k], lam[k], 1e-8 * lam[k]) << k;
}

TEST(Eigen, SlicingFindsEveryCopyOfRepeatedAndClusteredEigenvalues) {
  // Six uncoupled fixed-fixed spring chains of N unit masses: five identical (every
  // eigenvalue exactly five-fold) and one 1e-7 stiffer (a cluster 1e-7 wide around
  // each). Closed form: lambda_j = 2 k (1 - cos(j pi / (N + 1))), j = 1..N (Gantmacher
  // and Krein, Oscillation Matrices and Kernels, 1950; any text on the discrete string).
  // Single-vector Lanczos sees one direction per eigenvalue; the Sturm counts must
  // bring back the other copies.
  const int N = 60, copies = 6;
  const double k_cluster = 1.0 + 1e-7;
  std::vector<Eigen::Triplet<double>> t;
  SparseMatrix M(N * copies, N * copies);
  for (int c = 0; c < copies; ++c) {
    const double k = c == copies - 1 ? k_cluster : 1.0;
    for (int i = 0; i < N; ++i) {
      const int r = c * N + i;
      t.emplace_back(r, r, 2.0 * k);
      if (i + 1 < N) {
        t.emplace_back(r, r + 1, -k);
        t.emplace_back(r + 1, r, -k);
      }
      M.insert(r, r) = 1.0;
    }
  }
  SparseMatrix K(N * copies, N * copies);
  K.setFromTriplets(t.begin(), t.end());
  auto lambda = [&](int j, double k) {
    return 2.0 * k * (1.0 - std::cos(j * std::numbers::pi / (N + 1)));
  };
  const int levels = 25;  // eigenvalue levels below the limit
  const double upper = 0.5 * (lambda(levels, k_cluster) + lambda(levels + 1, 1.0));
  SliceOptions o;
  o.window_modes = 16;  // smaller than one level's six copies times three: many windows
  SliceStats stats;
  o.stats = &stats;
  // {split, block}: one interval (0) or two halves solved concurrently (100); -1: one
  // interval with Spectra's implicitly restarted Lanczos in the windows (the solver before
  // the thick-restart one). Block 1 is the single-vector thick restart; block Lanczos with
  // 4 (fewer than the five exact copies and the cluster: Krylov blocks alone cannot see
  // them all either) and 8 vectors (more than the six, so a block can hold every copy).
  const int configs[][2] = {{0, 1}, {100, 1}, {-1, 1}, {0, 4}, {100, 4}, {0, 8}};
  for (const auto& config : configs) {
    const int split = config[0];
    o.lanczos_block = config[1];
    o.parallel_min_modes = split < 0 ? 0 : split;
    o.spectra_windows = split < 0;
    SCOPED_TRACE(testing::Message() << "split " << split << " block " << config[1]);
    const EigenPairs ep = sliced_eigenpairs(K, M, -0.1, upper, 10000, o);
    ASSERT_EQ(ep.values.size(), copies * levels);  // none missed, none twice
    // Single-vector Lanczos: the next shift's count exposes the copies a window missed;
    // those stretches are redone with a count at the cut and deflation. (Blocks of 4 and 8
    // found every copy in their windows here, round-off feeding the fifth and sixth into
    // the block of 4, so their windows are not asserted either way.)
    if (config[1] == 1) {
      EXPECT_GT(stats.careful_windows, 0);
    }
    // Every window, the deflated reruns included, by the solver asked for.
    EXPECT_EQ(stats.thick_restart_runs, split < 0 ? 0 : stats.lanczos_runs);
    EXPECT_EQ(stats.block_runs, config[1] > 1 ? stats.lanczos_runs : 0);
    for (int j = 1; j <= levels; ++j)
      for (int c = 0; c < copies; ++c) {
        const int idx = (j - 1) * copies + c;  // five exact copies, then the stiffer one
        const double ref = lambda(j, c == copies - 1 ? k_cluster : 1.0);
        EXPECT_NEAR(ep.values[idx], ref, 1e-10 * ref) << "level " << j << " copy " << c;
      }
    const Eigen::MatrixXd G = ep.vectors.transpose() * (M * ep.vectors);
    EXPECT_LT((G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff(), 1e-8);
    for (Eigen::Index m = 0; m < ep.values.size(); ++m) {
      const Eigen::VectorXd v = ep.vectors.col(m);
      EXPECT_LT((K * v - ep.values[m] * (M * v)).norm(), 1e-8 * (K * v).norm()) << m;
    }
  }
}

TEST(Eigen, SlicingThroughExhaustedKrylovSpaces) {
  // Four eigenvalues 1, 2, 3, 4, each 60-fold (K diagonal, M = I, n = 240): a Krylov space
  // from one start vector has dimension 4, so each window's thick-restart Lanczos meets an
  // invariant subspace every 4 steps and must continue from fresh directions M-orthogonal
  // to the basis until its pairs are complete; windows of 120 pairs (n / 2) see two levels.
  // Closed form: every copy of 1, 2 and 3 lies in (0.5, 3.5).
  const int copies = 60, n = 4 * copies;
  SparseMatrix K(n, n), M(n, n);
  for (int i = 0; i < n; ++i) {
    K.insert(i, i) = 1.0 + static_cast<double>(i % 4);  // levels interleaved in the numbering
    M.insert(i, i) = 1.0;
  }
  SliceOptions o;
  o.window_modes = 128;
  o.parallel_min_modes = 0;
  SliceStats stats;
  o.stats = &stats;
  // Block 3: a block of three vectors meets the invariant subspace in its second step,
  // partway through a block, and every block of the dimension-4 Krylov space is
  // rank-deficient. (Window 128: the windows' 257-vector basis would not fit n = 240 with a
  // block, so they take the single-vector solver; window 100 fits blocks of 3.)
  for (const int block : {1, 3}) {
    SCOPED_TRACE(block);
    o.lanczos_block = block;
    o.window_modes = block == 1 ? 128 : 100;
    const EigenPairs ep = sliced_eigenpairs(K, M, 0.5, 3.5, 1000, o);
    ASSERT_EQ(ep.values.size(), 3 * copies);
    EXPECT_GT(stats.fresh_starts, 0);
    EXPECT_EQ(stats.thick_restart_runs, stats.lanczos_runs);
    EXPECT_EQ(stats.block_runs, block > 1 ? stats.lanczos_runs : 0);
    for (int k = 0; k < 3 * copies; ++k) {
      const double ref = 1.0 + static_cast<double>(k / copies);
      EXPECT_NEAR(ep.values[k], ref, 1e-12 * ref) << k;
      const Eigen::VectorXd v = ep.vectors.col(k);
      EXPECT_LT((K * v - ep.values[k] * (M * v)).norm(), 1e-10) << k;
    }
    const Eigen::MatrixXd G = ep.vectors.transpose() * (M * ep.vectors);
    EXPECT_LT((G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff(), 1e-10);
  }
}

}  // namespace
}  // namespace vbi::linsolve
