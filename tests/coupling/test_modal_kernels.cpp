// The modal step's vector kernels against plain loops in long double, at lengths that hit
// every branch of each variant: shorter than one register, exact multiples of the 4-, 8- and
// 16-mode blocks, and remainders of every size. Tolerance: a few ulp of the sum of the
// absolute values of the terms (the worst-case round-off of a reordered sum; Higham,
// Accuracy and Stability of Numerical Algorithms, 2nd ed., eq. 4.4).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "modal_kernels.h"
#include "vbi/core/simd.h"

namespace {

using namespace vbi::coupling::kernels;

constexpr double kUlps = 64 * 2.2e-16;
const int kLengths[] = {1, 3, 4, 7, 8, 9, 15, 16, 17, 31, 33, 64, 101, 1387};

std::vector<double> random_vector(std::mt19937& g, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = u(g);
  return v;
}

// Random d, v and a of each member of a lockstep group, and the pointer arrays the shared
// kernels take.
struct Members {
  std::vector<std::vector<double>> d, v, a;
  std::vector<const double*> dp, vp, ap;
  Members(std::mt19937& g, int n, int members) {
    for (int k = 0; k < members; ++k) {
      d.push_back(random_vector(g, n));
      v.push_back(random_vector(g, n));
      a.push_back(random_vector(g, n));
    }
    for (int k = 0; k < members; ++k) {
      dp.push_back(d[k].data());
      vp.push_back(v[k].data());
      ap.push_back(a[k].data());
    }
  }
};

// `count` rows of random cubic coefficients at s = (r + 0.5) / count, in two lists that
// differ only in where U goes (each its own buffer): the same rows swept twice.
struct TwinRows {
  std::vector<std::vector<double>> c;
  std::vector<double> u[2];
  std::vector<HornerRow> lists[2];
  TwinRows(std::mt19937& g, int n, int count) : c(4 * static_cast<std::size_t>(count)) {
    for (auto& x : c) x = random_vector(g, n);
    for (int l = 0; l < 2; ++l) {
      u[l].resize(static_cast<std::size_t>(n) * count);
      for (int r = 0; r < count; ++r)
        lists[l].push_back(
            {{c[4 * r].data(), c[4 * r + 1].data(), c[4 * r + 2].data(), c[4 * r + 3].data()},
             (r + 0.5) / count,
             u[l].data() + static_cast<std::size_t>(n) * r,
             nullptr});
    }
  }
};

// VBI_SIMD caps the variants (ctest runs this file at avx2 and at baseline too): the level
// in use must not exceed the cap, or those runs would test the widest variants again.
TEST(ModalKernels, TheLevelInUseRespectsVbiSimd) {
  using vbi::core::SimdLevel;
  const char* cap = std::getenv("VBI_SIMD");
  const SimdLevel level = vbi::core::simd_level();
  if (cap == nullptr) GTEST_SKIP() << "running at " << vbi::core::simd_level_name(level);
  const std::string c(cap);
  if (c == "baseline") {
    EXPECT_EQ(level, SimdLevel::baseline);
  } else if (c == "avx2") {
    EXPECT_LE(static_cast<int>(level), static_cast<int>(SimdLevel::avx2));
  }
}

TEST(ModalKernels, HornerDotsMatchTheCubicAndItsSlope) {
  std::mt19937 g(1);
  for (int n : kLengths) {
    auto c0 = random_vector(g, n), c1 = random_vector(g, n), c2 = random_vector(g, n),
         c3 = random_vector(g, n), d = random_vector(g, n), v = random_vector(g, n),
         a = random_vector(g, n);
    const double s = 0.3125;
    std::vector<double> u(static_cast<std::size_t>(n));
    double dots[4];
    horner_dots(n, c0.data(), c1.data(), c2.data(), c3.data(), s, d.data(), v.data(), a.data(),
                u.data(), dots);
    long double ref[4] = {0, 0, 0, 0}, mag[4] = {0, 0, 0, 0};
    for (int m = 0; m < n; ++m) {
      const long double x = c0[m] + s * (c1[m] + s * (c2[m] + s * (long double)c3[m]));
      const long double slope = c1[m] + s * (2.0L * c2[m] + 3.0L * s * c3[m]);
      EXPECT_NEAR(u[m], (double)x, 8 * kUlps) << "n = " << n << ", m = " << m;
      const long double t[4] = {x * d[m], x * v[m], x * a[m], slope * d[m]};
      for (int k = 0; k < 4; ++k) {
        ref[k] += t[k];
        // The products of the four coefficients, bounded: |c_p| s^p |d| summed over p.
        mag[k] += std::fabs(t[k]) + (std::fabs(c0[m]) + std::fabs(c1[m]) + std::fabs(c2[m]) +
                                     3.0 * std::fabs(c3[m])) *
                                        4.0 * std::fabs(k == 1 ? v[m] : (k == 2 ? a[m] : d[m]));
      }
    }
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(dots[k], (double)ref[k], kUlps * (double)mag[k]) << "n = " << n << ", k = " << k;
  }
}

TEST(ModalKernels, ChannelLoadsAreSubtractedThroughTheDiagonal) {
  std::mt19937 g(2);
  for (int n : kLengths)
    for (int nc : {1, 5, 12}) {
      const long ld = n + 3;  // a leading dimension beyond the rows
      auto U = random_vector(g, static_cast<int>(ld) * nc), w = random_vector(g, nc),
           dinv = random_vector(g, n), a0 = random_vector(g, n);
      std::vector<double> out(static_cast<std::size_t>(n));
      subtract_channel_loads(n, nc, U.data(), ld, w.data(), dinv.data(), a0.data(), out.data());
      for (int m = 0; m < n; ++m) {
        long double load = 0, mag = std::fabs(a0[m]);
        for (int i = 0; i < nc; ++i) {
          load += (long double)w[i] * U[i * ld + m];
          mag += std::fabs(w[i] * U[i * ld + m] * dinv[m]);
        }
        EXPECT_NEAR(out[m], (double)(a0[m] - dinv[m] * load), kUlps * (double)mag);
      }
    }
}

TEST(ModalKernels, WeightedBlockIsTheDiagonallyWeightedInnerProduct) {
  std::mt19937 g(3);
  for (int n : kLengths) {
    std::vector<std::vector<double>> x, y;
    for (int k = 0; k < 4; ++k) {
      x.push_back(random_vector(g, n));
      y.push_back(random_vector(g, n));
    }
    auto dinv = random_vector(g, n);
    const double* a[4] = {x[0].data(), x[1].data(), x[2].data(), x[3].data()};
    const double* b[4] = {y[0].data(), y[1].data(), y[2].data(), y[3].data()};
    double t[16];
    weighted_block(n, a, b, dinv.data(), t);
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q) {
        long double ref = 0, mag = 0;
        for (int m = 0; m < n; ++m) {
          ref += (long double)dinv[m] * x[p][m] * y[q][m];
          mag += std::fabs(dinv[m] * x[p][m] * y[q][m]);
        }
        EXPECT_NEAR(t[4 * p + q], (double)ref, kUlps * (double)mag) << n << " " << p << " " << q;
      }
  }
}

TEST(ModalKernels, CubicRowsAddEachTermsCoefficientsTimesItsRow) {
  std::mt19937 g(4);
  for (int n : kLengths)
    for (int nterms : {1, 12, 20}) {
      std::vector<std::vector<double>> rows;
      std::vector<const double*> ptr;
      for (int k = 0; k < nterms; ++k) rows.push_back(random_vector(g, n));
      for (const auto& r : rows) ptr.push_back(r.data());
      auto c = random_vector(g, 4 * nterms);
      const long ld = n + 1;
      auto out = random_vector(g, static_cast<int>(4 * ld));
      const auto before = out;
      add_cubic_rows(n, nterms, ptr.data(), c.data(), out.data(), ld);
      for (int p = 0; p < 4; ++p)
        for (int m = 0; m < n; ++m) {
          long double ref = before[p * ld + m], mag = std::fabs(ref);
          for (int k = 0; k < nterms; ++k) {
            ref += (long double)c[4 * k + p] * rows[k][m];
            mag += std::fabs(c[4 * k + p] * rows[k][m]);
          }
          EXPECT_NEAR(out[p * ld + m], (double)ref, kUlps * (double)mag);
        }
      // The padding between columns is left alone.
      for (int p = 0; p < 4; ++p) EXPECT_EQ(out[p * ld + n], before[p * ld + n]);
    }
}

// The lockstep group's sweep: every member's dots are those of horner_dots_many on its own
// vectors, bit for bit, and U is the same, at lengths with one and several chunks and a
// remainder, row counts over one and several of the kernel's groups, and member counts that
// divide its slots or not (and beyond them: the member-by-member fallback).
TEST(ModalKernels, SharedHornerDotsEqualEachMembersOwnSweepBitForBit) {
  std::mt19937 g(11);
  for (int n : {1, 16, 21, 256, 257, 1387})
    for (int count : {1, 7, 16})
      for (int members : {1, 2, 3, 4, 5, 6, 10, 33, 65}) {
        std::vector<std::vector<double>> c(4 * static_cast<std::size_t>(count));
        for (auto& x : c) x = random_vector(g, n);
        const Members mv(g, n, members);
        const auto &d = mv.d, &v = mv.v, &a = mv.a;
        const auto &dp = mv.dp, &vp = mv.vp, &ap = mv.ap;
        const auto un = static_cast<std::size_t>(n) * count;
        std::vector<double> u_shared(un), u_own(un);
        std::vector<double> shared(4 * static_cast<std::size_t>(count * members));
        std::vector<HornerRow> rows;
        for (int r = 0; r < count; ++r)
          rows.push_back(
              {{c[4 * r].data(), c[4 * r + 1].data(), c[4 * r + 2].data(), c[4 * r + 3].data()},
               (r + 0.25) / count,
               u_shared.data() + static_cast<std::size_t>(n) * r,
               nullptr});
        horner_dots_shared(n, count, rows.data(), members, dp.data(), vp.data(), ap.data(),
                           shared.data());
        for (int k = 0; k < members; ++k) {
          std::vector<double> own(4 * static_cast<std::size_t>(count));
          std::vector<HornerRow> mine = rows;
          for (int r = 0; r < count; ++r) {
            mine[r].u = u_own.data() + static_cast<std::size_t>(n) * r;
            mine[r].dots = own.data() + 4 * r;
          }
          horner_dots_many(n, count, mine.data(), d[k].data(), v[k].data(), a[k].data());
          for (int r = 0; r < count; ++r)
            for (int q = 0; q < 4; ++q)
              ASSERT_EQ(own[4 * r + q], shared[4 * (r * members + k) + q])
                  << "n = " << n << ", rows " << count << ", members " << members << ", member "
                  << k << ", row " << r << ", dot " << q;
          ASSERT_EQ(u_own, u_shared) << "n = " << n << ", members " << members;
        }
      }
}

// Without the slope (no convective damping) a sweep forms three sums per member: they must be
// the slope sweep's own, bit for bit, with dots[3] zero, for one run and for a lockstep group,
// at lengths with a masked or scalar rest and member counts over one and several tiles.
TEST(ModalKernels, SweepsWithoutTheSlopeKeepTheOtherDotsBitForBit) {
  std::mt19937 g(13);
  for (int n : {1, 5, 16, 21, 256, 300, 1387})
    for (int members : {1, 3, 4, 7, 10}) {
      const int count = 6;
      TwinRows rows(g, n, count);
      const Members mv(g, n, members);
      const auto &dp = mv.dp, &vp = mv.vp, &ap = mv.ap;
      const auto& with = rows.lists[0];
      auto& without = rows.lists[1];
      const auto &u_with = rows.u[0], &u_without = rows.u[1];
      const auto nd = 4 * static_cast<std::size_t>(count * members);
      std::vector<double> dots_with(nd), dots_without(nd, 1.0);
      horner_dots_shared(n, count, with.data(), members, dp.data(), vp.data(), ap.data(),
                         dots_with.data(), true);
      horner_dots_shared(n, count, without.data(), members, dp.data(), vp.data(), ap.data(),
                         dots_without.data(), false);
      ASSERT_EQ(u_with, u_without) << "n = " << n << ", members " << members;
      for (std::size_t i = 0; i < nd; ++i)
        ASSERT_EQ(dots_without[i], i % 4 == 3 ? 0.0 : dots_with[i])
            << "n = " << n << ", members " << members << ", entry " << i;
      // A single run's sweep without the slope gives member 0's dots.
      std::vector<double> own(4 * static_cast<std::size_t>(count));
      for (int r = 0; r < count; ++r) without[r].dots = own.data() + 4 * r;
      horner_dots_many(n, count, without.data(), dp[0], vp[0], ap[0], false);
      for (int r = 0; r < count; ++r)
        for (int q = 0; q < 4; ++q)
          ASSERT_EQ(own[4 * r + q], dots_without[4 * (r * members) + q])
              << "n = " << n << ", row " << r << ", dot " << q;
    }
}

// The lockstep group's load pass: each member's accelerations are subtract_channel_loads'
// for its own weights, bit for bit, for every tile of members and remainder of modes.
TEST(ModalKernels, SharedChannelLoadsEqualEachMembersOwnPassBitForBit) {
  std::mt19937 g(5);
  for (int n : {1, 15, 16, 17, 33, 1387})
    for (int nc : {1, 6, 13})
      for (int members : {1, 2, 5, 6, 7, 13}) {
        const long ld = n + 3;
        const auto U = random_vector(g, static_cast<int>(ld) * nc);
        const auto dinv = random_vector(g, n);
        std::vector<std::vector<double>> w, a0,
            out(static_cast<std::size_t>(members), std::vector<double>(n));
        std::vector<const double*> wp, ap;
        std::vector<double*> op;
        for (int k = 0; k < members; ++k) {
          w.push_back(random_vector(g, nc));
          a0.push_back(random_vector(g, n));
        }
        for (int k = 0; k < members; ++k) {
          wp.push_back(w[k].data());
          ap.push_back(a0[k].data());
          op.push_back(out[k].data());
        }
        subtract_channel_loads_shared(n, nc, U.data(), ld, members, wp.data(), dinv.data(),
                                      ap.data(), op.data());
        for (int k = 0; k < members; ++k) {
          std::vector<double> own(static_cast<std::size_t>(n));
          subtract_channel_loads(n, nc, U.data(), ld, w[k].data(), dinv.data(), a0[k].data(),
                                 own.data());
          ASSERT_EQ(own, out[k]) << "n = " << n << ", nc = " << nc << ", members " << members
                                 << ", member " << k;
        }
      }
}

}  // namespace

// The multi-row sweep goes over the modes in chunks and the rows in groups: each row's U and
// dots must be those of the single-row kernel exactly (the same sums in the same order), for
// lengths around the chunk (256 modes) and counts around the group (16 rows).
TEST(ModalKernels, HornerDotsManyEqualsTheRowByRowSweepBitForBit) {
  std::mt19937 g(7);
  for (int n : {1, 7, 16, 255, 256, 257, 512, 600, 1387})
    for (int count : {1, 3, 12, 16, 17, 40}) {
      const auto d = random_vector(g, n), v = random_vector(g, n), a = random_vector(g, n);
      std::vector<std::vector<double>> c(4 * static_cast<std::size_t>(count));
      for (auto& x : c) x = random_vector(g, n);
      std::vector<double> s(static_cast<std::size_t>(count));
      for (int r = 0; r < count; ++r) s[r] = (r + 0.5) / count;
      std::vector<double> u1(static_cast<std::size_t>(n) * count),
          u2(static_cast<std::size_t>(n) * count), dots1(4 * count), dots2(4 * count);
      std::vector<HornerRow> rows;
      for (int r = 0; r < count; ++r) {
        const double* k[4] = {c[4 * r].data(), c[4 * r + 1].data(), c[4 * r + 2].data(),
                              c[4 * r + 3].data()};
        horner_dots(n, k[0], k[1], k[2], k[3], s[r], d.data(), v.data(), a.data(),
                    u1.data() + static_cast<std::size_t>(n) * r, dots1.data() + 4 * r);
        rows.push_back({{k[0], k[1], k[2], k[3]},
                        s[r],
                        u2.data() + static_cast<std::size_t>(n) * r,
                        dots2.data() + 4 * r});
      }
      horner_dots_many(n, count, rows.data(), d.data(), v.data(), a.data());
      EXPECT_EQ(u1, u2) << "n = " << n << ", count = " << count;
      EXPECT_EQ(dots1, dots2) << "n = " << n << ", count = " << count;
      // And against the long-double sums, as HornerDotsMatchTheCubicAndItsSlope.
      const int r = count - 1;
      long double ref = 0, mag = 0;
      for (int m = 0; m < n; ++m) {
        const long double x =
            c[4 * r][m] + s[r] * (c[4 * r + 1][m] +
                                  s[r] * (c[4 * r + 2][m] + s[r] * (long double)c[4 * r + 3][m]));
        ref += x * v[m];
        mag += std::fabs(x * v[m]) + 4.0 * std::fabs(v[m]) *
                                         (std::fabs(c[4 * r][m]) + std::fabs(c[4 * r + 1][m]) +
                                          std::fabs(c[4 * r + 2][m]) + std::fabs(c[4 * r + 3][m]));
      }
      EXPECT_NEAR(dots2[4 * r + 1], (double)ref, kUlps * (double)mag) << n << " " << count;
    }
}

// The pass that forms each member's a0 and lays d, v, a0 out for the group sweep: a0 must be
// load_free_acceleration's bit for bit (a group member's run is its single run's), the layout
// the documented one with zeros past the last mode (the sweep's last block reads them).
TEST(ModalKernels, LoadFreeBlocksGiveEachMembersA0AndTheInterleavedLayout) {
  std::mt19937 g(17);
  for (int n : kLengths)
    for (int members = 2; members <= kMaxBlockMembers; ++members) {
      const auto dinv = random_vector(g, n), c = random_vector(g, n), k = random_vector(g, n);
      const Members mv(g, n, members);
      std::vector<std::vector<double>> a0(static_cast<std::size_t>(members),
                                          std::vector<double>(static_cast<std::size_t>(n), 7.0));
      std::vector<double*> a0p;
      for (auto& x : a0) a0p.push_back(x.data());
      Eigen::VectorXd X = Eigen::VectorXd::Constant(member_blocks_size(n, members), 9.0);
      load_free_blocks(n, dinv.data(), c.data(), k.data(), members, mv.dp.data(), mv.vp.data(),
                       a0p.data(), X.data());
      for (int t = 0; t < members; ++t) {
        std::vector<double> own(static_cast<std::size_t>(n));
        load_free_acceleration(n, dinv.data(), c.data(), k.data(), mv.d[t].data(), mv.v[t].data(),
                               own.data());
        ASSERT_EQ(own, a0[t]) << "n = " << n << ", members " << members << ", member " << t;
        if (!member_blocks_apply(members)) continue;  // only the AVX-512 sweep reads X
        for (int m = 0; m < (n + 7) / 8 * 8; ++m) {
          const bool in = m < n;
          const auto um = static_cast<std::size_t>(m);
          for (int q = 0; q < 3; ++q) {
            const double want = !in ? 0.0 : q == 0 ? mv.d[t][um] : q == 1 ? mv.v[t][um] : own[um];
            ASSERT_EQ(want, X[(3 * members * (m / 8) + 3 * t + q) * 8 + m % 8])
                << "n = " << n << ", members " << members << ", member " << t << ", mode " << m
                << ", quantity " << q;
          }
        }
      }
    }
}

// The group sweep reading the members from that layout gives what it gives from their vectors.
TEST(ModalKernels, SharedHornerDotsFromTheInterleavedLayoutAreThoseFromTheVectors) {
  std::mt19937 g(19);
  for (int n : {1, 16, 21, 127, 128, 129, 1387})
    for (int members = 2; members <= kMaxBlockMembers; ++members) {
      const int count = 12;
      TwinRows rows(g, n, count);
      const Members mv(g, n, members);
      Eigen::VectorXd X = Eigen::VectorXd::Zero(member_blocks_size(n, members));
      for (int t = 0; t < members; ++t)
        for (int m = 0; m < n; ++m) {
          const auto um = static_cast<std::size_t>(m);
          const long at = (3L * members * (m / 8) + 3 * t) * 8 + m % 8;
          X[at] = mv.d[t][um];
          X[at + 8] = mv.v[t][um];
          X[at + 16] = mv.a[t][um];
        }
      const auto &r1 = rows.lists[0], &r2 = rows.lists[1];
      const auto &u1 = rows.u[0], &u2 = rows.u[1];
      const auto nd = 4 * static_cast<std::size_t>(count * members);
      std::vector<double> from_vectors(nd), from_blocks(nd);
      horner_dots_shared(n, count, r1.data(), members, mv.dp.data(), mv.vp.data(), mv.ap.data(),
                         from_vectors.data());
      horner_dots_shared(n, count, r2.data(), members, mv.dp.data(), mv.vp.data(), mv.ap.data(),
                         from_blocks.data(), true, X.data());
      ASSERT_EQ(from_vectors, from_blocks) << "n = " << n << ", members " << members;
      ASSERT_EQ(u1, u2) << "n = " << n << ", members " << members;
    }
}
