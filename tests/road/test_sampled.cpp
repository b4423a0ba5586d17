#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "vbi/road/sampled.h"

namespace vbi::road {
namespace {

TEST(SampledProfile, ReproducesAClassBRoughnessToWellBelowAMicrometre) {
  RoughnessSpec spec;  // class B geometric mean, 0.011..2.83 cycles/m, 1000 harmonics
  spec.track_coherence = 0.5;
  auto source = std::make_shared<HarmonicProfile>(spec);
  SampledProfile sampled(source, -10.0, 110.0, 0.02);
  double worst_h = 0, worst_s = 0;
  for (double x = -9.9; x < 109.9; x += 0.0137) {
    for (int track = 0; track < 2; ++track) {
      worst_h = std::max(worst_h, std::abs(sampled.height(x, track) - source->height(x, track)));
      worst_s = std::max(worst_s, std::abs(sampled.slope(x, track) - source->slope(x, track)));
    }
  }
  // Hermite error ~ h^4/384 |r''''|: with h = 2 cm, sub-micrometre heights, slopes to 1e-4 of their
  // size.
  EXPECT_LT(worst_h, 1e-7);
  EXPECT_LT(worst_s, 1e-4);
  // Outside the table the source answers.
  EXPECT_DOUBLE_EQ(sampled.height(600.0, 0), source->height(600.0, 0));
}

TEST(TabulatedByFft, NodesAreTheExactHarmonicSums) {
  RoughnessSpec spec;
  spec.track_coherence = 0.5;
  spec.seed = 7;
  auto source = std::make_shared<HarmonicProfile>(spec);
  // 800 m: three FFT blocks of 1 / dn = 355 m, so the block joins are exercised too.
  auto table = tabulate_by_fft(source, -123.4, 676.6, 0.02);
  ASSERT_LE(table->spacing(), 0.02);
  double scale_h = 0, scale_s = 0, worst_h = 0, worst_s = 0;
  for (std::size_t i = 0; i < table->samples(); i += 97)
    for (int t = 0; t < 2; ++t) {
      const double x = table->x0() + static_cast<double>(i) * table->spacing();
      scale_h = std::max(scale_h, std::abs(source->height(x, t)));
      scale_s = std::max(scale_s, std::abs(source->slope(x, t)));
      worst_h = std::max(worst_h, std::abs(table->height(x, t) - source->height(x, t)));
      worst_s = std::max(worst_s, std::abs(table->slope(x, t) - source->slope(x, t)));
    }
  // Round-off of a 32768-point FFT of 1000 terms against the direct sum: ~1e-12 relative.
  EXPECT_LT(worst_h, 1e-10 * scale_h);
  EXPECT_LT(worst_s, 1e-10 * scale_s);
}

TEST(TabulatedByFft, BetweenNodesFollowsTheHarmonicSum) {
  RoughnessSpec spec;
  auto source = std::make_shared<HarmonicProfile>(spec);
  auto table = tabulate_by_fft(source, -10.0, 110.0, 0.02);
  SampledProfile at_2cm(source, -10.0, 110.0, 0.02);
  double worst_fft = 0, worst_2cm = 0;
  for (double x = -9.9; x < 109.9; x += 0.0137) {
    const double exact = source->height(x, 0);
    worst_fft = std::max(worst_fft, std::abs(table->height(x, 0) - exact));
    worst_2cm = std::max(worst_2cm, std::abs(at_2cm.height(x, 0) - exact));
  }
  // Hermite error ~ h^4/384 |r''''|: the FFT grid (1.08 cm) is finer than 2 cm, so its
  // interpolation error is (1.08 / 2)^4 ~ 1/12 of the 2 cm table's.
  EXPECT_LT(worst_fft, 1e-8);
  EXPECT_LT(worst_fft, 0.25 * worst_2cm);
}

}  // namespace
}  // namespace vbi::road
