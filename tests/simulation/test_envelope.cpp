// The deflection and acceleration envelopes along the deck (vbi/simulation/envelope.h)
// against a closed form and against the probe history recorded at the same cadence.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "case_text.h"
#include "vbi/simulation/envelope.h"
#include "vbi/simulation/run_case.h"

namespace vbi::simulation {
namespace {

constexpr double kL = 30.0, kE = 2.94e10, kI = 8.65;

// A force crossing slowly: speed parameter v / (2 f1 L) = 2 / (2 * 4.64 Hz * 30 m) = 0.007,
// so the dynamic part is under 1 % of the static deflection (Fryba, Vibration of Solids and
// Structures under Moving Loads, 1999, Sec. 1.3: DAF ~ 1 + alpha for small alpha).
std::string beam_scene(int output_every) {
  return R"(
[bridge]
type = "simple-beam"
length_m = 30.0
E_Pa = 2.94e10
I_m4 = 8.65
mass_per_length_kg_m = 3.6e4
elements = 30
[analysis]
modes = 6
damping_ratio = 0.02
steps_per_period = 20.0
output_every = )" +
         std::to_string(output_every) +
         R"(
[[vehicles]]
name = "f"
preset = "moving-force"
speed_m_s = 2.0
start_m = 0.0
)";
}

using test::parse_case;

// Static deflection (downward positive) at x of a simply supported beam under P at a:
// Gere & Goodno, Mechanics of Materials, Appendix G, Table G-2 case 5,
// v = P b x (L^2 - b^2 - x^2) / (6 E I L) for x <= a, b = L - a; mirrored for x > a.
double static_deflection(double P, double a, double x) {
  if (x > a) return static_deflection(P, kL - a, kL - x);
  const double b = kL - a;
  return P * b * x * (kL * kL - b * b - x * x) / (6.0 * kE * kI * kL);
}

TEST(Envelope, SlowCrossingEnvelopeIsTheStaticInfluenceEnvelope) {
  CaseSpec spec = parse_case(beam_scene(1));
  PreparedCase prep(spec);
  const auto r = run_realisation(prep, prep.base_seed(), RunOptions{});
  const auto& e = r.envelope;
  ASSERT_EQ(e.x_m.size(), 201u);
  EXPECT_DOUBLE_EQ(e.x_m.front(), 0.0);
  EXPECT_DOUBLE_EQ(e.x_m.back(), kL);
  double P = 0;
  for (double f : spec.vehicles[0].model.constant_load) P += f;
  ASSERT_GT(P, 0);
  const double peak = P * kL * kL * kL / (48.0 * kE * kI);  // midspan, load at midspan
  for (std::size_t i = 0; i < e.x_m.size(); ++i) {
    // The envelope of the static influence line: the worst load position for this x.
    double worst = 0;
    for (int k = 0; k <= 3000; ++k)
      worst = std::max(worst, static_deflection(P, kL * k / 3000.0, e.x_m[i]));
    // 2 % of the peak covers the dynamic part (< 1 %) and truncation to 6 modes (< 0.3 %
    // for a point load, the series of 1/n^4).
    EXPECT_NEAR(-e.w_min_m[i], worst, 0.02 * peak) << "x = " << e.x_m[i];
  }
  EXPECT_NEAR(-*std::min_element(e.w_min_m.begin(), e.w_min_m.end()), peak, 0.02 * peak);
}

TEST(Envelope, AtTheProbeItIsTheHistorysExtremeAtTheSameCadence) {
  for (int every : {1, 7}) {
    CaseSpec spec = parse_case(beam_scene(every));
    PreparedCase prep(spec);
    const auto r = run_realisation(prep, prep.base_seed(), RunOptions{});
    const auto& e = r.envelope;
    EXPECT_EQ(e.every_steps, every);
    // The projection runs in single precision (envelope.h): 1e-6 of the peak.
    // Station 100 of 201 is midspan, where the beam's probe sits (same lane, y = 0).
    ASSERT_NEAR(e.x_m[100], kL / 2, 1e-12);
    const auto& cols = r.history.columns;
    const auto col = [&](const std::string& name) {
      return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
    };
    const std::size_t cw = col("midspan.w_m"), ca = col("midspan.a_m_s2");
    ASSERT_LT(ca, cols.size());
    double wmin = 1e300, wmax = -1e300, amax = 0;
    for (const auto& row : r.history.rows) {
      wmin = std::min(wmin, row[cw]);
      wmax = std::max(wmax, row[cw]);
      amax = std::max(amax, std::abs(row[ca]));
    }
    EXPECT_NEAR(e.w_min_m[100], wmin, 1e-6 * std::abs(wmin)) << "every " << every;
    EXPECT_NEAR(e.w_max_m[100], wmax, 1e-6 * std::abs(wmin)) << "every " << every;
    EXPECT_NEAR(e.a_absmax_m_s2[100], amax, 1e-6 * amax) << "every " << every;
    // The probe maxima see every step, the envelope every k-th: never more extreme.
    EXPECT_GE(e.w_min_m[100], r.probes.at("midspan").deflection_min_m);
  }
}

TEST(Envelope, NotRecordedWithoutTheHistory) {
  CaseSpec spec = parse_case(beam_scene(1));
  PreparedCase prep(spec);
  RunOptions o;
  o.record_history = false;
  EXPECT_TRUE(run_realisation(prep, prep.base_seed(), o).envelope.empty());
}

TEST(Envelope, LargestAbsProjectionIsTheLargestEntryOfTheProduct) {
  // Against the double-precision product it replaces (the renderer's automatic
  // amplification): random rows and states with a planted largest entry of known sign,
  // sizes that leave partial SIMD tiles and a partial block of states.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (const auto& [n, rows, cols] : {std::array{37, 5, 3}, std::array{230, 41, 150}}) {
    Eigen::MatrixXf R(n, rows), Q(n, cols);
    for (Eigen::Index i = 0; i < R.size(); ++i) R.data()[i] = u(rng);
    for (Eigen::Index i = 0; i < Q.size(); ++i) Q.data()[i] = u(rng);
    // Row 2 against state 1: all terms positive and twice as large, so it is the largest
    // in magnitude by far; negated, so the sign of the extreme does not matter.
    R.col(2) = 2.0f * R.col(2).cwiseAbs();
    Q.col(1) = -2.0f * Q.col(1).cwiseAbs();
    const Eigen::MatrixXd exact = R.cast<double>().transpose() * Q.cast<double>();
    const double expected = exact.cwiseAbs().maxCoeff();
    EXPECT_DOUBLE_EQ(expected, std::abs(exact(2, 1)));
    const double largest = largest_abs_projection(R, Q);
    // Single-precision sums of n terms: within a few float epsilons of the terms' sum.
    EXPECT_NEAR(largest, expected, 1e-6 * n * expected) << n;
  }
  EXPECT_EQ(largest_abs_projection(Eigen::MatrixXf(4, 0), Eigen::MatrixXf(4, 3)), 0.0);
}

}  // namespace
}  // namespace vbi::simulation
