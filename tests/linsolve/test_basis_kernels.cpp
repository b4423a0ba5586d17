// The thick-restart Lanczos kernels (src/linsolve/src/basis_kernels.h). The restart's
// basis product at the process's SIMD
// level against the plain loop in long double, for shapes that hit every branch: fewer
// rows than one register block, exact multiples of the 8- and 16-row blocks, every row
// remainder, and column counts below, at and off the 4-column groups. Tolerance: a few ulp
// of the sum of the absolute values of the terms (the worst-case round-off of a reordered
// sum; Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., eq. 4.4).
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "basis_kernels.h"
#include "vbi/core/simd.h"
#include "vbi/linsolve/mass_product.h"

namespace {

using vbi::linsolve::kernels::multiply;
namespace kernels = vbi::linsolve::kernels;

TEST(BasisKernels, ProductMatchesPlainLoops) {
  std::mt19937 g(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const long n : {1L, 5L, 8L, 15L, 16L, 17L, 31L, 33L, 100L, 20292L})
    for (const long m : {1L, 3L, 49L})
      for (const long k : {1L, 3L, 4L, 5L, 36L}) {
        const long lda = n + 3, ldb = m + 1, ldc = n + 2;  // leading dimensions honoured
        std::vector<double> A(static_cast<size_t>(lda * m)), B(static_cast<size_t>(ldb * k));
        for (double& x : A) x = u(g);
        for (double& x : B) x = u(g);
        std::vector<double> C(static_cast<size_t>(ldc * k), 7.0);
        multiply(n, m, k, A.data(), lda, B.data(), ldb, C.data(), ldc);
        for (long c = 0; c < k; ++c)
          for (long r = 0; r < n; ++r) {
            long double s = 0.0L, abs_sum = 0.0L;
            for (long i = 0; i < m; ++i) {
              const long double t = static_cast<long double>(A[r + i * lda]) * B[i + c * ldb];
              s += t;
              abs_sum += std::fabs(t);
            }
            ASSERT_NEAR(C[r + c * ldc], static_cast<double>(s),
                        static_cast<double>(abs_sum) * 16 * 2.2e-16)
                << vbi::core::simd_level_name(vbi::core::simd_level()) << " n " << n << " m " << m
                << " k " << k << " row " << r << " col " << c;
          }
        // Between the columns (ldc > n) nothing is written.
        for (long c = 0; c < k; ++c)
          for (long r = n; r < ldc; ++r) ASSERT_EQ(C[r + c * ldc], 7.0);
      }
}

// The Gram-Schmidt pass's two products (c = Z^T w, w -= V c): at either vector level the
// bits of the plain loops written in the order the header states (so AVX2 and AVX-512 runs
// agree bit for bit), at the baseline (Eigen) within the reordered-sum bound above. The
// row counts cover every remainder of the 4- and 8-row steps and the arch's 20,292; the
// column counts fall below, on and off the 4-column groups; nothing past n is written.
TEST(BasisKernels, GramSchmidtProductsFollowTheirStatedOrder) {
  const bool vector_level = vbi::core::simd_level() != vbi::core::SimdLevel::baseline;
  std::mt19937 g(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const long n : {1L, 3L, 7L, 8L, 9L, 12L, 15L, 16L, 17L, 100L, 20292L})
    for (const long k : {1L, 3L, 4L, 5L, 8L, 31L, 36L}) {
      const long lda = n + 3;
      std::vector<double> A(static_cast<size_t>(lda * k)), x(static_cast<size_t>(n) + 2);
      std::vector<double> c(static_cast<size_t>(k));
      for (double& v : A) v = u(g);
      for (double& v : x) v = u(g);
      for (double& v : c) v = u(g);
      std::vector<double> y(static_cast<size_t>(k)), y_ref(y.size());
      kernels::transpose_product(n, k, A.data(), lda, x.data(), y.data());
      kernels::transpose_product_reference(n, k, A.data(), lda, x.data(), y_ref.data());
      std::vector<double> w = x, w_ref = x;
      kernels::subtract_product(n, k, A.data(), lda, c.data(), w.data());
      kernels::subtract_product_reference(n, k, A.data(), lda, c.data(), w_ref.data());
      const char* level = vbi::core::simd_level_name(vbi::core::simd_level());
      for (long j = 0; j < k; ++j) {
        double abs_sum = 0.0;
        for (long i = 0; i < n; ++i) abs_sum += std::fabs(A[i + j * lda] * x[i]);
        if (vector_level)
          ASSERT_EQ(y[j], y_ref[j]) << level << " n " << n << " k " << k << " col " << j;
        else
          ASSERT_NEAR(y[j], y_ref[j], abs_sum * 16 * 2.2e-16) << level << " n " << n << " k " << k;
      }
      for (long i = 0; i < n; ++i) {
        double abs_sum = std::fabs(x[i]);
        for (long j = 0; j < k; ++j) abs_sum += std::fabs(A[i + j * lda] * c[j]);
        if (vector_level)
          ASSERT_EQ(w[i], w_ref[i]) << level << " n " << n << " k " << k << " row " << i;
        else
          ASSERT_NEAR(w[i], w_ref[i], abs_sum * 16 * 2.2e-16) << level << " n " << n << " k " << k;
      }
      for (long i = n; i < n + 2; ++i) ASSERT_EQ(w[i], x[i]);
    }
}

// A bitwise symmetric sparse matrix: a diagonal of 2 + U(-1, 1) and, per row, min_extra
// to max_extra tries at an off-diagonal pair; with `empty_rows`, rows and columns i with
// i % 11 == 5 hold nothing.
Eigen::SparseMatrix<double> random_symmetric(long n, std::mt19937_64& rng, int min_extra,
                                             int max_extra, bool empty_rows) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> extra(min_extra, max_extra);
  auto empty = [&](long i) { return empty_rows && i % 11 == 5; };
  std::vector<Eigen::Triplet<double>> t;
  for (long i = 0; i < n; ++i) {
    if (empty(i)) continue;
    t.emplace_back(i, i, 2.0 + u(rng));
    for (int e = extra(rng); e > 0; --e) {
      const long j = static_cast<long>(rng() % static_cast<std::uint64_t>(n));
      if (j == i || empty(j)) continue;
      const double v = u(rng);
      t.emplace_back(i, j, v);
      t.emplace_back(j, i, v);
    }
  }
  Eigen::SparseMatrix<double> M(n, n);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
  return M;
}

// The mass products must be Eigen's M^T x bit for bit (the Lanczos step used that product
// before, and a cached solve must not depend on which ran): a symmetric pattern with rows of
// 0 to 9 entries (so the four interleaved rows have different lengths and some none),
// n = 4 q + 0..3 and column counts around the groups of 4.
TEST(BasisKernels, MassProductsAreEigensBitForBit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const long n : {1L, 3L, 4L, 5L, 37L, 202L, 403L}) {
    const Eigen::SparseMatrix<double> M = random_symmetric(n, rng, 0, 4, true);
    for (const long k : {1L, 3L, 4L, 5L, 9L}) {
      Eigen::MatrixXd X(n, k);
      for (long i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
      Eigen::MatrixXd want(n, k);
      for (long c = 0; c < k; ++c) want.col(c).noalias() = M.transpose() * X.col(c);
      Eigen::MatrixXd one(n, k), many = Eigen::MatrixXd::Constant(n + 1, k, 7.0);
      for (long c = 0; c < k; ++c)
        kernels::symmetric_product(n, M.outerIndexPtr(), M.innerIndexPtr(), M.valuePtr(),
                                   X.col(c).data(), one.col(c).data());
      kernels::symmetric_products(n, k, M.outerIndexPtr(), M.innerIndexPtr(), M.valuePtr(),
                                  X.data(), n, many.data(), n + 1);
      for (long c = 0; c < k; ++c)
        for (long i = 0; i < n; ++i) {
          ASSERT_EQ(std::memcmp(&one(i, c), &want(i, c), sizeof(double)), 0)
              << "n " << n << " column " << c << " row " << i;
          ASSERT_EQ(std::memcmp(&many(i, c), &want(i, c), sizeof(double)), 0)
              << "n " << n << " of " << k << " columns, column " << c << " row " << i;
        }
      for (long c = 0; c < k; ++c) ASSERT_EQ(many(n, c), 7.0);  // nothing past n written
    }
  }
}

// The public form for a block of columns (a view into a larger matrix, as post_process
// passes it): for a bitwise symmetric M the rows' sums are the columns' scatter sums term
// for term, so Eigen's M X bit for bit; for a non-symmetric one it is M^T X.
TEST(BasisKernels, SymmetricProductOfAColumnBlockIsEigensProduct) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr long n = 311;
  const Eigen::SparseMatrix<double> M = random_symmetric(n, rng, 3, 3, false);
  const Eigen::MatrixXd all = Eigen::MatrixXd::Random(n, 70);
  Eigen::MatrixXd Y;
  vbi::linsolve::symmetric_product(M, all.middleCols(3, 66), Y);
  const Eigen::MatrixXd want = M * all.middleCols(3, 66);
  ASSERT_EQ(Y.rows(), n);
  ASSERT_EQ(Y.cols(), 66);
  EXPECT_EQ(std::memcmp(Y.data(), want.data(), sizeof(double) * static_cast<std::size_t>(Y.size())),
            0);
  // Not symmetric: the rows of M^T, i.e. M^T X.
  Eigen::SparseMatrix<double> A = M;
  A.coeffRef(0, n - 1) += 1.0;
  A.makeCompressed();
  vbi::linsolve::symmetric_product(A, all, Y);
  EXPECT_LT((Y - Eigen::MatrixXd(A.transpose() * all)).cwiseAbs().maxCoeff(), 1e-13);
}

}  // namespace
