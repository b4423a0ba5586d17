#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "vbi/core/error.h"
#include "vbi/road/profile.h"
#include "vbi/road/sampled.h"

namespace vbi::road {
namespace {

constexpr double kPi = std::numbers::pi;

// In-place iterative radix-2 FFT (Cooley-Tukey), written for the test so the
// periodogram does not depend on any library.
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> w = std::polar(1.0, -2 * kPi / static_cast<double>(len));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> wk = 1.0;
      for (std::size_t k = 0; k < len / 2; ++k) {
        const auto u = a[i + k], v = a[i + k + len / 2] * wk;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        wk *= w;
      }
    }
  }
}

std::vector<double> sample(const Profile& p, int track, std::size_t n, double dx) {
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = p.height(static_cast<double>(i) * dx, track);
  return r;
}

double variance(const std::vector<double>& r) {
  double m = 0, s = 0;
  for (double v : r) m += v;
  m /= static_cast<double>(r.size());
  for (double v : r) s += (v - m) * (v - m);
  return s / static_cast<double>(r.size());
}

// Closed-form integral of G_d(n) = G0 (n / n0)^-2 over [a, b].
double psd_integral_w2(double g0, double a, double b) { return g0 * 0.01 * (1.0 / a - 1.0 / b); }

TEST(Iso8608, ClassTableMatchesTheStandard) {
  // verification-cases.md table (ISO 8608 / GB/T 7031), 1e-6 m^3.
  const double geo[8] = {16, 64, 256, 1024, 4096, 16384, 65536, 262144};
  for (int c = 0; c < 8; ++c) {
    const char k = static_cast<char>('A' + c);
    EXPECT_DOUBLE_EQ(iso8608_gd_n0(k, Level::kGeometricMean), geo[c] * 1e-6);
    EXPECT_DOUBLE_EQ(iso8608_gd_n0(k, Level::kLower), geo[c] * 0.5e-6);
    EXPECT_DOUBLE_EQ(iso8608_gd_n0(k, Level::kUpper), geo[c] * 2e-6);
  }
  EXPECT_THROW(iso8608_gd_n0('I', Level::kLower), InputError);
}

// One long record of the default band (class B, 0.011..2.83 cycles/m, 1000
// harmonics) sampled every 0.1 m: 2^18 samples = 26.2 km, i.e. about 74 DFT bins
// between neighbouring harmonics.
struct Record {
  static constexpr std::size_t kN = std::size_t{1} << 18;
  static constexpr double kDx = 0.1;
  RoughnessSpec spec;
  std::vector<double> left;
  std::vector<double> tabulated;  ///< the same record read from its FFT tabulation (as a run does)
  Record() {
    spec.gd_n0 = iso8608_gd_n0('B', Level::kGeometricMean);
    auto source = std::make_shared<HarmonicProfile>(spec);
    left = sample(*source, 0, kN, kDx);
    tabulated = sample(*tabulate_by_fft(source, 0.0, kN * kDx, 0.02), 0, kN, kDx);
  }
};

const Record& record() {
  static const Record r;
  return r;
}

TEST(HarmonicProfile, VarianceIsThePsdIntegral) {
  // Tolerance 3 %: the midpoint rule over 1000 harmonics of n^-2 is within 0.5 %
  // of the integral, and cross terms between harmonics over a 26 km record are
  // O(1 / (pi L dn)) = 0.4 % per neighbouring pair.
  const auto& rec = record();
  const double expected = psd_integral_w2(rec.spec.gd_n0, rec.spec.n1, rec.spec.n2);
  EXPECT_NEAR(variance(rec.left), expected, 0.03 * expected);
}

TEST(HarmonicProfile, PaperConventionDoublesTheVariance) {
  RoughnessSpec iso, paper;
  iso.gd_n0 = paper.gd_n0 = 64e-6;
  paper.convention = AmplitudeConvention::kPaper;
  const HarmonicProfile a(iso), b(paper);
  std::vector<double> ra = sample(a, 0, 1 << 15, 0.1), rb = sample(b, 0, 1 << 15, 0.1);
  // Same phases, amplitudes sqrt(2) larger: exactly twice the variance.
  // With VarianceIsThePsdIntegral this makes the paper's variance twice the integral.
  EXPECT_NEAR(variance(rb), 2.0 * variance(ra), 1e-9 * variance(ra));
}

void expect_periodogram_matches_psd(const std::vector<double>& record_heights) {
  const auto& rec = record();
  const std::size_t n = Record::kN;
  std::vector<std::complex<double>> x(record_heights.begin(), record_heights.end());
  fft(x);
  const double length = static_cast<double>(n) * Record::kDx;
  // One-sided periodogram G(n_j) = 2 |X_j|^2 dx / N at n_j = j / L.
  auto periodogram = [&](std::size_t j) {
    return 2.0 * std::norm(x[j]) * Record::kDx / static_cast<double>(n);
  };
  // Bands of 50 harmonics with edges midway between harmonics, so every
  // harmonic's power falls inside one band. Band-average periodogram vs the
  // band-average of G_d (closed form). Tolerance 5 %: midpoint-rule error of
  // n^-2 over 50 harmonics is below 1.5 % in the lowest band, leakage across
  // an edge ~37 bins away is below 0.1 %.
  const auto& s = rec.spec;
  const double dn = (s.n2 - s.n1) / s.harmonics;
  for (int band = 0; band < s.harmonics / 50; ++band) {
    const double a = s.n1 + band * 50 * dn, b = a + 50 * dn;
    const auto j0 = static_cast<std::size_t>(std::ceil(a * length));
    const auto j1 = static_cast<std::size_t>(std::floor(b * length));
    double sum = 0;
    for (std::size_t j = j0; j <= j1; ++j) sum += periodogram(j);
    const double measured = sum / length;  // integral of the periodogram over the band
    const double expected = psd_integral_w2(s.gd_n0, a, b);
    EXPECT_NEAR(measured, expected, 0.05 * expected) << "band " << a << ".." << b << " cycles/m";
  }
}

TEST(HarmonicProfile, PeriodogramMatchesThePsdAcrossTheBand) {
  expect_periodogram_matches_psd(record().left);
}

TEST(TabulatedByFft, PeriodogramMatchesThePsdAcrossTheBand) {
  // The profile a run actually reads (FFT tabulation, Hermite interpolation) keeps the
  // ISO 8608 spectrum it was made from, and its variance.
  const auto& rec = record();
  expect_periodogram_matches_psd(rec.tabulated);
  const double expected = psd_integral_w2(rec.spec.gd_n0, rec.spec.n1, rec.spec.n2);
  EXPECT_NEAR(variance(rec.tabulated), expected, 0.03 * expected);
  double worst = 0;
  for (std::size_t i = 0; i < rec.left.size(); ++i)
    worst = std::max(worst, std::abs(rec.tabulated[i] - rec.left[i]));
  EXPECT_LT(worst, 1e-8);  // m, against the direct harmonic sum over all 26 km
}

TEST(HarmonicProfile, IsDeterministicForASeed) {
  RoughnessSpec s;
  s.seed = 42;
  const HarmonicProfile a(s), b(s);
  s.seed = 43;
  const HarmonicProfile c(s);
  EXPECT_EQ(a.height(123.4, 0), b.height(123.4, 0));
  EXPECT_NE(a.height(123.4, 0), c.height(123.4, 0));
}

// Cross-correlation coefficient of the tracks over a record. A white band
// (w = 0) with many harmonics makes the sampling error of an independent pair
// about 1 / sqrt(2 N) = 0.022 for N = 1000.
double track_correlation(double coherence) {
  RoughnessSpec s;
  s.waviness = 0.0;
  s.n1 = 0.1;
  s.n2 = 2.1;
  s.harmonics = 1000;
  s.track_coherence = coherence;
  const HarmonicProfile p(s);
  const std::size_t n = 12500;
  const auto l = sample(p, 0, n, 0.2), r = sample(p, 1, n, 0.2);
  double sl = 0, sr = 0, slr = 0;
  for (std::size_t i = 0; i < n; ++i) sl += l[i] * l[i], sr += r[i] * r[i], slr += l[i] * r[i];
  return slr / std::sqrt(sl * sr);
}

TEST(HarmonicProfile, TrackCoherence) {
  EXPECT_LT(std::abs(track_correlation(0.0)), 0.1);  // ~4.5 sampling sigma
  EXPECT_NEAR(track_correlation(0.6), 0.6, 0.1);
  RoughnessSpec s;
  s.track_coherence = 1.0;
  const HarmonicProfile p(s);
  for (double x : {0.0, 17.3, 512.9}) {
    EXPECT_EQ(p.height(x, 0), p.height(x, 1));
    EXPECT_EQ(p.slope(x, 0), p.slope(x, 1));
  }
}

TEST(HarmonicProfile, SlopeIsTheDerivativeOfHeight) {
  RoughnessSpec s;
  s.track_coherence = 0.3;
  const HarmonicProfile p(s);
  for (int track : {0, 1})
    for (double x : {3.0, 77.7, 1234.5}) {
      const double h = 1e-4;
      const double fd = (p.height(x + h, track) - p.height(x - h, track)) / (2 * h);
      // Central difference error h^2/6 |r'''| with |r'''| <= sum a_k (2 pi n_k)^3.
      EXPECT_NEAR(p.slope(x, track), fd, 1e-7) << x;
    }
}

TEST(HarmonicProfile, RejectsBadSpecs) {
  RoughnessSpec s;
  s.n2 = s.n1;
  try {
    HarmonicProfile p(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("roughness.n2"), std::string::npos);
  }
  s = RoughnessSpec{};
  s.track_coherence = 1.5;
  EXPECT_THROW(HarmonicProfile{s}, InputError);
}

TEST(Features, ShapesAndTheirIntegrals) {
  const Feature bump{10.0, 2.0, 0.04, FeatureShape::kCosineBump};
  EXPECT_DOUBLE_EQ(feature_height(bump, 9.9), 0.0);
  EXPECT_NEAR(feature_height(bump, 11.0), 0.04, 1e-15);
  EXPECT_NEAR(feature_height(bump, 12.5), 0.0, 1e-15);
  EXPECT_NEAR(feature_primitive(bump, 20.0), 0.04 * 2.0 / 2.0, 1e-15);  // mean height h/2 over L
  const Feature ramp{5.0, 4.0, -0.02, FeatureShape::kRamp};
  EXPECT_NEAR(feature_height(ramp, 7.0), -0.01, 1e-15);
  EXPECT_NEAR(feature_height(ramp, 100.0), -0.02, 1e-15);
  EXPECT_NEAR(feature_slope(ramp, 6.0), -0.005, 1e-15);
  const Feature step{3.0, 0.0, 0.015, FeatureShape::kStep};
  EXPECT_DOUBLE_EQ(feature_height(step, 2.999), 0.0);
  EXPECT_DOUBLE_EQ(feature_height(step, 3.0), 0.015);
  // Primitives are the integrals of the heights (midpoint rule, fine grid).
  for (const Feature& f : {bump, ramp, step}) {
    double sum = 0;
    const int m = 200000;
    const double h = 20.0 / m;
    for (int i = 0; i < m; ++i) sum += feature_height(f, (i + 0.5) * h) * h;
    EXPECT_NEAR(feature_primitive(f, 20.0), sum, 1e-6);
  }
}

TEST(RoadSurface, SumsRoughnessAndFeatures) {
  auto rough = std::make_shared<HarmonicProfile>(RoughnessSpec{});
  const Feature bump{50.0, 1.0, 0.03, FeatureShape::kCosineBump};
  const RoadSurface road(rough, {bump}, 0.0);
  for (double x : {10.0, 50.25, 50.5}) {
    EXPECT_NEAR(road.height(x, 0), rough->height(x, 0) + feature_height(bump, x), 1e-15);
    EXPECT_NEAR(road.slope(x, 1), rough->slope(x, 1) + feature_slope(bump, x), 1e-12);
  }
  EXPECT_THROW(RoadSurface(nullptr, {Feature{0, 0, 0.01, FeatureShape::kRamp}}, 0.0), InputError);
  EXPECT_THROW(RoadSurface(nullptr, {}, -0.1), InputError);
}

TEST(RoadSurface, PatchAverageOfAStepIsARamp) {
  // A 20 mm step seen through a 0.25 m tyre patch rises linearly over the patch.
  const RoadSurface road(nullptr, {Feature{10.0, 0.0, 0.02, FeatureShape::kStep}}, 0.25);
  EXPECT_NEAR(road.height(9.8, 0), 0.0, 1e-15);
  EXPECT_NEAR(road.height(10.0, 0), 0.01, 1e-15);
  EXPECT_NEAR(road.height(10.0625, 0), 0.015, 1e-15);
  EXPECT_NEAR(road.height(10.2, 0), 0.02, 1e-15);
  EXPECT_NEAR(road.slope(10.05, 0), 0.02 / 0.25, 1e-12);
}

TEST(RoadSurface, PatchAverageOfRoughnessMatchesNumericalAverage) {
  RoughnessSpec s;
  s.track_coherence = 0.5;
  auto rough = std::make_shared<HarmonicProfile>(s);
  const double patch = 0.3;
  const RoadSurface road(rough, {Feature{20.0, 0.5, 0.01, FeatureShape::kCosineBump}}, patch);
  for (int track : {0, 1})
    for (double x : {5.0, 20.1, 20.4}) {
      // Reference: midpoint rule over the raw sum with 3000 points; its error
      // (patch^2/24 N^2 |r''|) is far below 1e-9 m.
      const int m = 3000;
      double sum = 0;
      for (int i = 0; i < m; ++i) {
        const double u = x - patch / 2 + (i + 0.5) * patch / m;
        sum += rough->height(u, track) +
               feature_height(Feature{20.0, 0.5, 0.01, FeatureShape::kCosineBump}, u);
      }
      EXPECT_NEAR(road.height(x, track), sum / m, 1e-9) << x;
      const double h = 1e-5;
      EXPECT_NEAR(road.slope(x, track),
                  (road.height(x + h, track) - road.height(x - h, track)) / (2 * h), 1e-6);
    }
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::path(VBI_TEST_BINARY_DIR) / ("road_test_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(TabulatedProfile, ReadsCsvAndInterpolates) {
  const auto p =
      write_file("ok.csv",
                 "# measured profile\nstation_m,left_m,right_m\n0,0,0.001\n1,0.002,0.001\n"
                 "3,0.002,-0.003\n");
  const auto prof = read_profile_csv(p.string());
  EXPECT_NEAR(prof->height(0.5, 0), 0.001, 1e-15);
  EXPECT_NEAR(prof->height(2.0, 1), -0.001, 1e-15);
  EXPECT_NEAR(prof->slope(2.0, 1), -0.002, 1e-15);
  EXPECT_DOUBLE_EQ(prof->height(-5.0, 1), 0.001);  // level road outside the table
  EXPECT_DOUBLE_EQ(prof->height(9.0, 0), 0.002);
  // Exact window mean of the piecewise-linear profile: over [0, 2] the left
  // track integrates to 0.001 + 0.002 = 0.003, mean 0.0015.
  EXPECT_NEAR(prof->mean_height(1.0, 0, 2.0), 0.0015, 1e-15);
  const auto two = write_file("two.csv", "station_m,height_m\n0,0\n2,0.004\n");
  EXPECT_NEAR(read_profile_csv(two.string())->height(1.0, 1), 0.002, 1e-15);
}

std::string csv_error(const std::string& name, const std::string& text) {
  const auto p = write_file(name, text);
  try {
    read_profile_csv(p.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TabulatedProfile, CsvErrorsNameFileAndLine) {
  std::string msg = csv_error("bad1.csv", "station_m,left_m,right_m\n0,0,0\n1,abc,0\n");
  EXPECT_NE(msg.find("road_test_bad1.csv:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'abc'"), std::string::npos) << msg;
  msg = csv_error("bad2.csv", "station_m,left_m,right_m\n0,0,0\n0,0,0\n");
  EXPECT_NE(msg.find("road_test_bad2.csv:3:"), std::string::npos) << msg;
  msg = csv_error("bad3.csv", "x,y\n0,0\n");
  EXPECT_NE(msg.find("road_test_bad3.csv:1:"), std::string::npos) << msg;
  msg = csv_error("bad4.csv", "station_m,left_m,right_m\n0,0\n");
  EXPECT_NE(msg.find(":2:"), std::string::npos) << msg;
  EXPECT_THROW(read_profile_csv("/nonexistent/profile.csv"), InputError);
}

}  // namespace
}  // namespace vbi::road
